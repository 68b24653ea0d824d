"""The program: ``python -m emaspec`` and the ``emaspec`` console script.

The Ctrl-C handling (emaspec.interrupt, standard library only) is in place before the
command line (typer, numpy) is imported.
"""


def main() -> None:
    from emaspec import interrupt

    def program() -> int:
        from emaspec.cli import run

        return run()

    interrupt.run(program)


if __name__ == "__main__":
    main()
