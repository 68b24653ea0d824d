"""emaspec: a specification compiler for aircraft electromechanical actuators.

The public API::

    import emaspec
    loaded = emaspec.load_spec("specs/tvc.yaml")      # LoadedSpec: .spec (SI floats), .findings
    report = emaspec.check_paths("specs/")            # Report: .findings, .exit_code (a str is one path)
    for finding in report.findings:
        print(finding.location, finding.code, finding.message)
"""

__version__ = "0.1.0"

# The API is imported lazily, so that `emaspec --version` and `emaspec rules` stay quick.
_API = {
    "RULES": "emaspec.checks",
    "Finding": "emaspec.checks",
    "CheckOptions": "emaspec.runner",
    "FileReport": "emaspec.runner",
    "Report": "emaspec.runner",
    "check_file": "emaspec.runner",
    "check_paths": "emaspec.runner",
    "compute_drivers": "emaspec.runner",
    "DriversReport": "emaspec.runner",
    "LoadedSpec": "emaspec.checks.loading",
    "load_spec": "emaspec.checks.loading",
    "load_spec_text": "emaspec.checks.loading",
    "Spec": "emaspec.spec.model",
}

__all__ = ["__version__", *sorted(_API)]


def __getattr__(name: str):
    if name in _API:
        import importlib

        return getattr(importlib.import_module(_API[name]), name)
    raise AttributeError(f"module 'emaspec' has no attribute {name!r}")


def __dir__() -> list[str]:
    return __all__
