"""Mission profiles: recorded or simulated time series of an actuator or a hinge.

The readers' names are re-exported lazily: importing ``emaspec.profile.files`` (which the
fast ``check`` needs for the mission's file names) does not import the readers, numpy and
their format libraries.
"""

__all__ = ["ROLES", "Profile", "ProfileError", "iter_chunks", "read_profile", "write_csv", "write_parquet"]


def __getattr__(name: str):
    if name in __all__:
        from emaspec.profile import readers

        return getattr(readers, name)
    raise AttributeError(f"module 'emaspec.profile' has no attribute {name!r}")
