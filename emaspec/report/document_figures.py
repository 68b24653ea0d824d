"""The document's figures: analyses' figure data drawn by emaspec.report.figures (paper figs 7-22).

Called by the document builder; every format renders the same SVG bytes. The data is
computed here, the drawing is a function of emaspec.report.figures and that data, handed
to emaspec.report.drawing (drawn at once, or by a worker process while the run goes on).
"""

from __future__ import annotations

import math

from emaspec.report import drawing
from emaspec.report.model import Figure


def figure(ident: str, title: str, draw, *args, **kwargs) -> Figure:
    """The figure ``ident``: ``draw(*args, **kwargs)`` (a function of emaspec.report.figures) gives its SVG."""
    from emaspec.report import figures as fg

    return Figure(ident, title, f"{ident}.svg", drawing.draw(fg.svg, draw, *args, **kwargs), "svg")


def dynamic_figures(spec, dyn, unit, harmonic: bool, limits: tuple[float, float] | None = None) -> list[Figure]:
    """The Bode diagram and operating area (harmonic), or the step responses with ``limits`` (V, A)
    [m/s or rad/s, m/s^2 or rad/s^2], the verified ones where given, else the paper's bounds."""
    from emaspec.analyses import dynamics_figures as df
    from emaspec.report import figures as fg

    out = []
    if harmonic:
        bode = df.bode(spec, dyn)
        if bode is not None:
            out.append(
                figure("fig-bode", "Bode diagram of the model with the table's bounds (paper fig 9)", fg.bode, bode)
            )
        area = df.operating_area(spec, dyn)
        if area is not None:
            out.append(
                figure(
                    "fig-operating-area",
                    "Operating area in the frequency plane (paper fig 8)",
                    fg.operating_area,
                    area,
                    unit,
                )
            )
    else:
        traces = df.step_traces(spec, dyn, limits)
        if traces:
            title = "Saturated model's step responses against their limits (paper fig 7)"
            title += ", with the verified speed and acceleration limits" if limits else ", at the paper's bounds"
            from emaspec.spec import ids

            names = tuple(ids.step_id(spec, t.index, "time") for t in traces)
            out.append(figure("fig-steps", title, fg.step_traces, traces, unit, names))
    return [f for f in out if f is not None]


def pass_region_figure(verification, unit: str, stated=None, note: str = "", cite=None) -> Figure | None:
    """The saturated model's pass region over (V, A) with the paper's bounds and the least pair.

    ``cite``: a spec path -> the requirement identifiers it names (the document builder's
    ``cite_text``), for the legend of the requirements that bound the region.
    """
    import dataclasses

    from emaspec.analyses import dynamics_figures as df
    from emaspec.report import figures as fg

    data = df.pass_region_map(verification, stated, note)
    if data is None:
        return None
    if cite is not None:
        data = dataclasses.replace(data, boundaries=tuple((cite(path), mask) for path, mask in data.boundaries))
    return figure(
        "fig-pass-region",
        "Speed and acceleration limits with which the saturated model meets every requirement (paper fig 7)",
        fg.pass_region,
        data,
        unit,
    )


def ratio_window_figure(spec, kin) -> Figure | None:
    import numpy as np

    from emaspec.analyses.kinematics import linkage, ratio_window
    from emaspec.physics import kinematics as k
    from emaspec.report import figures as fg

    hinge = spec.limits.hinge
    if hinge.max_load is None or hinge.max_speed is None:
        return None
    bar = linkage(spec).three_bar
    li, bi = float(k.actuator_length(bar, 0.0)), abs(k.initial_angle(bar))
    travel = spec.limits.actuator.travel if spec.limits.actuator and spec.limits.actuator.travel else None
    arms = np.linspace(0.6, 1.6, 15) * bar.arm
    angles = np.linspace(bi - 0.5, min(bi + 0.5, math.pi - 0.05), 19)
    lo, hi = spec.kinematics.three_bar.hinge_range
    w = ratio_window(
        (-hi, -lo) if k.initial_angle(bar) < 0 else (lo, hi),
        hinge.max_load,
        hinge.max_speed,
        li,
        arms,
        angles,
        (travel[1] - travel[0]) if travel else None,
    )
    return figure("fig-ratio-window", "Reduction ratio operating window (paper fig 16)", fg.ratio_window, w)


def mission_figures(reduced) -> list[Figure]:
    import numpy as np

    from emaspec.report import figures as fg

    m = reduced.mission
    out = [
        figure(
            "fig-damage",
            "Damage over the stroke, over the life (paper fig 17)",
            fg.damage_distribution,
            m.distribution.edges,
            m.distribution.fatigue,
            m.distribution.wear,
            reduced.position_unit,
        )
    ]
    if m.thermal_series is not None:
        ts = m.thermal_series
        title = f"Filtered square load, worst case ({ts.model})"
        if ts.step_time:  # the model named once where the step goes through the same one
            same = ts.step_model == ts.model
            title += ", and the equivalent stall step" + (" through the same model" if same else f" ({ts.step_model})")
        step_t = np.asarray(ts.step_time) if ts.step_time else None
        step_y = np.asarray(ts.step_filtered_square_load) if ts.step_time else None
        series = (np.asarray(ts.time), np.asarray(ts.filtered_square_load), step_t, step_y)
        out.append(figure("fig-thermal", title + " (paper fig 22)", fg.thermal, *series, load_unit=reduced.load_unit))
    out.extend(cycle_figures(reduced))
    return [f for f in out if f is not None]


MAX_SPECTRA = 10  # phase curves a load spectrum draws beside the life's (all are in the reduced document)


def _spectra(reduced, what: str) -> tuple[list, int]:
    """([(label, range_edges, spectrum over the life, width)], phases in all): the life's count, then each
    profile's phases (each flight's count times the profile's flights), a profile without phases whole."""
    life = getattr(reduced.mission.cycles, what)
    series = [("life", life.range_edges, life.spectrum, life.width)]
    for p in reduced.profiles:
        n = p.provenance.count
        parts = [(f"{p.id}: {ph.phase}", ph.cycles) for ph in p.phases if ph.cycles is not None]
        for label, cycles in parts or [(p.id, p.cycles)]:
            c = getattr(cycles, what) if cycles is not None else None
            if c is not None and c.width is not None:
                series.append((label, c.range_edges, [x * n for x in c.spectrum], c.width))
    return series[: MAX_SPECTRA + 1], len(series) - 1


def cycle_figures(reduced) -> list[Figure]:
    """The load spectrum (life and phases) and the rainflow matrices of load and stroke over the life, where counted."""
    from emaspec.report import figures as fg

    cy = reduced.mission.cycles
    if cy is None or cy.load.width is None:
        return []
    load, phases = _spectra(reduced, "load")
    stroke, _ = _spectra(reduced, "stroke")
    title = "Load spectrum: cycles of at least a range of the actuator load and stroke, over the life and by phase"
    if phases > MAX_SPECTRA:
        title += f" (the first {MAX_SPECTRA} of {phases} phases)"
    out = [
        figure("fig-load-spectrum", title, fg.load_spectrum, load, stroke, reduced.load_unit, reduced.position_unit),
        figure(
            "fig-rainflow-matrix",
            "Rainflow matrix of the actuator load over the life, bins as stated in the text",
            fg.rainflow_matrix,
            cy.load.cells,
            cy.load.range_edges,
            cy.load.mean_edges,
            reduced.load_unit,
        ),
    ]
    if cy.stroke.width is not None:
        out.append(
            figure(
                "fig-stroke-rainflow-matrix",
                "Rainflow matrix of the actuator stroke over the life, bins as stated in the text",
                fg.rainflow_matrix,
                cy.stroke.cells,
                cy.stroke.range_edges,
                cy.stroke.mean_edges,
                reduced.position_unit,
                "stroke",
            )
        )
    return out


def architecture_figures(spec, arch, reduced) -> list[Figure]:
    import numpy as np

    from emaspec.report import figures as fg

    out = [figure("fig-technology", "Technology selection (paper fig 18)", fg.technology, arch)]
    if arch.power_rate is not None:
        out.append(figure("fig-power-rate", "Power and power rate (paper fig 20)", fg.power_rate, arch))
    motor = spec.motor
    if arch.van_de_straete is not None and motor is not None:
        per = 2 * math.pi / arch.output_per_rev  # motor radians per output unit at ratio 1
        sp = reduced.mission.severe_points if reduced is not None else None
        if sp is not None and sp.force:
            from emaspec.report.spectra import severe_points

            points = severe_points(sp).points  # all of them: those the table lists and the rest
            a, f, v = (np.array([p[i] for p in points]) for i in range(3))
            what = f"the mission's {len(points)} severe points"
        else:
            a = np.array([arch.acceleration.value if arch.acceleration else 0.0])
            f, v = np.array([arch.force.value]), np.array([arch.speed.value])
            what = "the drivers' point"
        t_star = motor.peak_torque / math.sqrt(motor.rotor_inertia)
        w_star = math.sqrt(motor.rotor_inertia) * motor.max_speed
        rng = arch.van_de_straete.n_star_range
        out.append(
            figure(
                "fig-van-de-straete",
                f"Van de Straete diagram of {what} with the spec motor (paper fig 19)",
                fg.van_de_straete,
                a * per,
                f / per,
                v * per,
                t_star,
                w_star,
                n_star=rng,
            )
        )
    return [f for f in out if f is not None]
