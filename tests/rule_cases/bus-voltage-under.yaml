# rule: EMA-CMP-006
# expect: none
# 270 V + 30 % = 351 V against 600 V modules (the usual class for a 270 V bus).
emaspec: 1
actuator: {id: T, name: TVC, motion: rotary}
power_electronics: {bus_voltage: 270 V, bus_overshoot: 30 %, breakdown_voltage: 600 V}
