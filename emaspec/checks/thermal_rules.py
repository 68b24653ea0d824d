"""EMA-THM rules: the motor's thermal requirements (paper 4.6): the rest between flights, the winding temperature."""

from __future__ import annotations

from collections.abc import Iterator

from emaspec.checks.findings import Finding
from emaspec.checks.registry import CheckContext, Rule


class RestWithoutEffect(Rule):
    """A rest after each flight is stated, but each flight starts cold: the rest changes nothing.

    Why: from cold the overheat peaks during the flight; the rest after it only cools
    the motor, so ``rest_time`` or ``rest_share`` can change the peak only when flights
    repeat, each from the state the previous one and its rest left (``start: periodic``,
    the default where a rest is stated). With ``start: cold`` the stated rest is parsed
    and then ignored: remove it, or remove ``start: cold``.

    Failing example:
        emaspec: 1
        actuator: {id: A, name: Aileron, motion: linear}
        thermal: {model: one_body, time_constant: 15 min, rest_share: 50 %, start: cold}
    """

    code, name, level = "EMA-THM-001", "thermal.rest-without-effect", "warning"

    def check(self, ctx: CheckContext) -> Iterator[Finding]:
        th = ctx.spec.thermal
        if th is None or th.start != "cold":
            return
        for key in ("rest_time", "rest_share"):
            value = getattr(th, key)
            if value is not None:
                unit = "s" if key == "rest_time" else "-"
                yield self.at(
                    ctx,
                    ("thermal", key),
                    f"thermal.{key} has no effect: each flight starts cold ({ctx.where(('thermal', 'start'))}), "
                    "and a rest after the peak cannot change it; remove start: cold to count the rest "
                    "between repeated flights",
                    value=value,
                    limit=0.0,
                    unit=unit,
                )
