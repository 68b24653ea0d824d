"""The bounds of the time grid a record is read on: plain numbers, importable without the readers
(and numpy), so that the fast ``check`` states them (emaspec.checks.reduction_rules) as the readers
enforce them (emaspec.profile.readers.validate, .align)."""

MAX_RESAMPLED = 500_000_000  # samples; beyond this a resampled grid would not fit in memory
# The finest resample grid. Absolutely: the step of 100 kHz, the highest rate emaspec synth
# writes (emaspec.profile.synth.RATE_RANGE; a test holds them equal) and past any flight
# record's actuator channels; finer, a 300 s record is 3e8 samples and more (1 us took 107 s,
# 1 ns never ended). Against the record: its finest clock's median step over MAX_UPSAMPLING:
# interpolation adds no content, and a grid two decades finer than the record's own samples
# already gives the dynamic filter a hundred steps a sample; finer only multiplies the work.
MIN_RESAMPLE = 1e-5  # [s]
