"""The program: ``python -m emaspec`` and the ``emaspec`` console script.

The Ctrl-C handling (emaspec.interrupt, standard library only) is in place before the
command line (typer, numpy) is imported, and the environment those imports read is checked
first: a SOURCE_DATE_EPOCH numpy cannot read (emaspec.sourcedate) is refused in one line,
exit 2, before numpy crashes on it. ``check`` runs without typer where its command
line is of a common form (emaspec.commands.check_argv); every other one goes to emaspec.cli.
"""

import gc
import os
import sys

# One BLAS thread unless the user says otherwise, set before numpy is imported: emaspec's
# matrix products are small (the thermal filter's 64 x 64 blocks), where a second thread
# costs more than it brings (the aileron's reduction: 0.17 s with one, 0.6 to 2 s with two
# on a shared 2-core machine); parallel work goes to processes (Dask, the figure workers).
for _name in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_name, "1")


def main() -> None:
    from emaspec import interrupt

    def program() -> int:
        from emaspec import sourcedate
        from emaspec.errors import UsageError

        try:
            sourcedate.source_date()
        except UsageError as exc:
            sys.stderr.write(f"emaspec: {exc}\n")
            return 2
        from emaspec import commands

        args = commands.check_argv(sys.argv[1:])
        if args is not None:
            if not args.get("deep"):
                # the fast check leaves about 1 kB of cyclic garbage a spec (exceptions of specs
                # with errors) while the collector's passes over what pydantic and numpy build at
                # import cost 0.02 s: no collector; --deep keeps it
                gc.disable()
            interrupt.exit_quickly()  # where the check left the teardown nothing to do (the shipped specs)
            return commands.run_check(args)
        from emaspec.cli import run

        return run()

    interrupt.run(program)


if __name__ == "__main__":
    main()
