# rule: EMA-CMP-006
# expect: EMA-CMP-006 6:81
# 270 V + 30 % = 351 V against 300 V modules.
emaspec: 1
actuator: {id: T, name: TVC, motion: rotary}
power_electronics: {bus_voltage: 270 V, bus_overshoot: 30 %, breakdown_voltage: 300 V}
