"""Figure data -> PNG or SVG bytes (the document's figures; paper figs 8, 9, 16-20, 22).

Every function takes figure data emaspec has already computed (SI, see
emaspec.analyses.dynamics_figures, .kinematics, .architecture and the reduced document)
and returns the bytes of a PNG drawn with matplotlib's Agg canvas: no pyplot, no GUI,
no state left behind. ``svg(function, ...)`` has it return an SVG instead: vector
graphics, readable at any zoom, its text drawn as paths (so a PDF that embeds it has no
text of its own from the figure: a search of the PDF finds the document's text only).
The document uses SVG; ``emaspec drivers --figures`` writes a PNG. The output is
deterministic: the same input gives the same bytes (matplotlib's default style whatever
the user's matplotlibrc, fixed size and dpi, no "Software", "Creator" or date metadata, a
fixed SVG hash salt for its element ids). Axes carry display units: degrees for angles, mm
for small lengths, Hz, kN above 1 kN, dB for gains, minutes or hours for long times;
numbers are written as the document writes them (emaspec.report.display).

Only the document renderer imports this module; ``emaspec check`` never does.
"""

from __future__ import annotations

import contextlib
import contextvars
import io
import math
from collections.abc import Callable, Iterator, Sequence

import numpy as np

from emaspec.report.display import _g

DPI = 150
SIZE = (7.0, 3.6)  # [in]: 1050 x 540 px
TALL = (7.0, 5.0)  # two stacked axes (Bode): 1050 x 750 px
PAD = 4.0  # [pt] between what a figure carries and its edge
MAX_CURVES = 200  # Van de Straete: at most this many point curves (a mission has about a hundred)
RPM = 60.0 / (2.0 * math.pi)  # rad/s -> rpm

_STYLE = {
    "font.size": 9.0,
    "axes.titlesize": 10.0,
    "axes.labelsize": 9.0,
    "legend.fontsize": 8.0,
    "xtick.labelsize": 8.0,
    "ytick.labelsize": 8.0,
    "axes.grid": True,
    "grid.alpha": 0.35,
    "grid.linewidth": 0.5,
    "lines.linewidth": 1.4,
    "legend.framealpha": 0.9,
    "hatch.linewidth": 0.6,
    "svg.fonttype": "path",  # text as paths: the same glyphs whatever fonts the reader has
    "svg.hashsalt": "emaspec",  # element ids from a fixed salt: the same bytes every run
}
FORMATS = ("png", "svg")
_FORMAT: contextvars.ContextVar[str] = contextvars.ContextVar("emaspec_figure_format", default="png")
_BOUND = "tab:red"  # requirement lines
_GREY = "0.55"


# ---- common -----------------------------------------------------------------------------------


@contextlib.contextmanager
def _style() -> Iterator[None]:
    """matplotlib's default style plus ours, whatever the matplotlibrc; restored on exit."""
    import matplotlib.style

    with matplotlib.style.context(["default", _STYLE]):
        yield


def _figure(size: tuple[float, float] = SIZE):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    fig = Figure(figsize=size, dpi=DPI)
    FigureCanvasAgg(fig)
    return fig


def _fit(fig) -> None:
    """Margins that hold what the axes carry (tick labels, axis labels, titles, legends beside
    them; a figure legend below them), measured once.

    matplotlib's constrained layout does the same in two measuring passes before the drawing
    pass, each laying out every tick label: about half of the figure's time. One pass with a
    pad is enough here: the figures have one column of axes (and a colorbar), fixed sizes.
    """
    from matplotlib.ticker import NullLocator
    from matplotlib.transforms import Bbox

    renderer = fig.canvas.get_renderer()
    width, height = fig.bbox.width, fig.bbox.height
    pad = PAD * DPI / 72.0  # [px]
    below = 0.0
    for legend in fig.legends:  # below the axes, centred, a pad above the figure's edge
        legend.set_loc("lower center")
        legend.set_bbox_to_anchor((0.5, pad / height), transform=fig.transFigure)
        legend.borderaxespad = 0.0
        below = max(below, legend.get_window_extent(renderer).height + pad)
    inner = Bbox.union([ax.bbox for ax in fig.axes])
    # unlabelled minor ticks take no room: measured without them (most of a log axis's ticks)
    quiet = [a for ax in fig.axes for a in (ax.xaxis, ax.yaxis) if not _labels_minor(a)]
    saved = [(a.get_minor_locator(), a.isDefault_minloc) for a in quiet]
    for a in quiet:
        a.set_minor_locator(NullLocator())
    outer = Bbox.union([ax.get_tightbbox(renderer) for ax in fig.axes])
    for a, (locator, default) in zip(quiet, saved, strict=True):
        a.set_minor_locator(locator)
        a.isDefault_minloc = default
    fig.subplots_adjust(
        left=(inner.x0 - outer.x0 + pad) / width,
        right=1.0 - (outer.x1 - inner.x1 + pad) / width,
        bottom=(inner.y0 - outer.y0 + pad + below) / height,
        top=1.0 - (outer.y1 - inner.y1 + pad) / height,
    )


def _labels_minor(axis) -> bool:
    """Whether ``axis`` may label its minor ticks: a log axis's default formatter does so only
    over at most ``minor_thresholds[0]`` decades (else too many labels)."""
    from matplotlib.ticker import LogFormatter, NullFormatter, NullLocator

    formatter = axis.get_minor_formatter()
    if isinstance(formatter, NullFormatter) or isinstance(axis.get_minor_locator(), NullLocator):
        return False
    if isinstance(formatter, LogFormatter):
        lo, hi = sorted(axis.get_view_interval())
        return not (lo > 0 and math.isfinite(hi) and math.log10(hi / lo) > formatter.minor_thresholds[0])
    return True


def svg(draw: Callable[..., bytes], *args, **kwargs) -> bytes:
    """``draw(*args, **kwargs)`` (a function of this module) as SVG instead of PNG."""
    token = _FORMAT.set("svg")
    try:
        return draw(*args, **kwargs)
    finally:
        _FORMAT.reset(token)


def _png(fig) -> bytes:
    """The figure's bytes: a PNG, or an SVG inside ``svg``."""
    _fit(fig)
    buf = io.BytesIO()
    if _FORMAT.get() == "svg":
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    else:
        fig.savefig(buf, format="png", dpi=DPI, metadata={"Software": None})
    return buf.getvalue()


def _position_display(position_unit: str, values=()) -> tuple[float, str]:
    """(factor, label) turning positions [m or rad] into mm (m when large) or degrees."""
    unit = position_unit.strip()
    if unit in ("rad", "rotary"):
        return 180.0 / math.pi, "deg"
    if unit in ("m", "linear"):
        finite = np.abs(np.asarray(values, dtype=float))
        finite = finite[np.isfinite(finite)]
        if finite.size and finite.max() >= 1.0:
            return 1.0, "m"
        return 1e3, "mm"
    return 1.0, unit


def _load_display(load_unit: str, largest: float) -> tuple[float, str]:
    """(factor, unit) for loads [N or N*m]: kN (kN*m) above 1 kN."""
    unit = "N·m" if load_unit.replace(" ", "") in ("N*m", "N.m", "Nm", "N·m") else load_unit
    if math.isfinite(largest) and largest >= 1e3:
        return 1e-3, "k" + unit
    return 1.0, unit


def _time_display(seconds: float) -> tuple[float, str]:
    """(factor, unit) for a time axis spanning ``seconds``: s, min or h."""
    if seconds >= 3 * 3600:
        return 1.0 / 3600, "h"
    if seconds >= 180:
        return 1.0 / 60, "min"
    return 1.0, "s"


def _positive(x) -> np.ndarray:
    """Values for a log axis: non-positive or non-finite ones become nan (not drawn)."""
    x = np.asarray(x, dtype=float)
    return np.where(np.isfinite(x) & (x > 0), x, np.nan)


def _log_ticks(axis) -> None:
    """Readable labels on a log axis of few decades: ticks at 1, 2, 5 a decade, plain numbers."""
    from matplotlib.ticker import FuncFormatter, LogLocator, NullFormatter

    lo, hi = sorted(axis.get_view_interval())
    if not (lo > 0 and math.isfinite(hi)) or math.log10(hi / lo) > 2.5:
        return
    axis.set_major_locator(LogLocator(base=10.0, subs=(1.0, 2.0, 5.0)))
    axis.set_major_formatter(FuncFormatter(lambda x, _pos: f"{x:g}"))
    axis.set_minor_formatter(NullFormatter())


def _empty(ax, text: str) -> None:
    ax.text(0.5, 0.5, text, ha="center", va="center", transform=ax.transAxes, color=_GREY)


def _fmt(x: float) -> str:
    """3 significant digits as the document writes them (grouped, no e-notation), a true minus sign."""
    return _g(x, 3).replace("-", "−")


def _si(x: float, unit: str) -> str:
    """``x`` [unit] with a k or M prefix where it reads better: 1960 W -> 1.96 kW."""
    for factor, prefix in ((1e6, "M"), (1e3, "k")):
        if abs(x) >= factor:
            return f"{_fmt(x / factor)} {prefix}{unit}"
    return f"{_fmt(x)} {unit}"


def _outside_legend(ax) -> None:
    ax.legend(loc="upper left", bbox_to_anchor=(1.01, 1.0), borderaxespad=0.0)


# ---- dynamics: Bode (fig 9), operating area (fig 8), steps ------------------------------------


def bode(b) -> bytes:
    """The derived model's gain [dB] and phase [deg] over log frequency [Hz], with the table's
    bounds as horizontal segments over each band (minimum dashed, maximum dotted); paper fig 9.

    ``b``: emaspec.analyses.dynamics_figures.Bode.
    """
    with _style():
        fig = _figure(TALL)
        ax_g, ax_p = fig.subplots(2, 1, sharex=True)
        f = np.asarray(b.frequency, dtype=float)
        with np.errstate(divide="ignore"):
            gain_db = 20.0 * np.log10(np.asarray(b.gain, dtype=float))
        phase = np.degrees(np.asarray(b.phase, dtype=float))
        ax_g.semilogx(f, gain_db, color="tab:blue", label="model")
        ax_p.semilogx(f, phase, color="tab:blue", label="model")
        f_lo, f_hi = float(np.min(f)), float(np.max(f))
        labelled = {"min": False, "max": False}
        for band in b.bands:
            x0, x1 = max(band.f_from, f_lo), min(band.f_to, f_hi)  # a band from 0 Hz starts at the plot's edge
            if not x1 > x0:
                continue
            for ax, value, kind, to_display in (
                (ax_g, band.gain_min, "min", lambda g: 20.0 * math.log10(g)),
                (ax_g, band.gain_max, "max", lambda g: 20.0 * math.log10(g)),
                (ax_p, band.phase_min, "min", math.degrees),
                (ax_p, band.phase_max, "max", math.degrees),
            ):
                if value is None or (ax is ax_g and value <= 0):
                    continue
                y = to_display(value)
                label = None
                if ax is ax_g and not labelled[kind]:
                    label = "table minimum" if kind == "min" else "table maximum"
                    labelled[kind] = True
                ax.plot(
                    [x0, x1], [y, y], color=_BOUND, linewidth=2.0, linestyle="--" if kind == "min" else ":", label=label
                )
        for band in b.bands:  # band edges, faint
            for edge in (band.f_from, band.f_to):
                if f_lo < edge < f_hi:
                    ax_g.axvline(edge, color=_GREY, linewidth=0.5, alpha=0.5)
                    ax_p.axvline(edge, color=_GREY, linewidth=0.5, alpha=0.5)
        from matplotlib.ticker import MultipleLocator

        span = float(np.nanmax(phase) - np.nanmin(phase)) if phase.size else 0.0
        ax_p.yaxis.set_major_locator(MultipleLocator(45.0 if span > 90 else 15.0))
        ax_g.set_xlim(f_lo, f_hi)
        _log_ticks(ax_p.xaxis)
        ax_g.set_ylabel("gain [dB]")
        ax_p.set_ylabel("phase [deg]")
        ax_p.set_xlabel("frequency [Hz]")
        ax_g.set_title("Bode diagram: model and harmonic table")
        ax_g.legend(loc="lower left")
        return _png(fig)


def operating_area(a, position_unit: str) -> bytes:
    """The demanded amplitude against the current-limited (eq 2) and voltage-limited (eq 3)
    amplitudes, linear and saturated (eq 4), log-log over frequency [Hz]; paper fig 8.

    Above the lower linear limit the actuator no longer follows linearly (light shade); above
    the lower saturated limit the amplitude is out of reach (dark shade). ``a``:
    emaspec.analyses.dynamics_figures.OperatingArea; ``position_unit``: "m" or "rad".
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        f = np.asarray(a.frequency, dtype=float)
        demand = np.asarray(a.demand, dtype=float)
        factor, unit = _position_display(position_unit, demand)
        series = (
            ("current limit, linear (eq 2)", a.current_linear, "tab:blue", "-"),
            ("current limit, saturated (eq 4)", a.current_saturated, "tab:blue", "--"),
            ("voltage limit, linear (eq 3)", a.voltage_linear, "tab:orange", "-"),
            ("voltage limit, saturated (eq 4)", a.voltage_saturated, "tab:orange", "--"),
        )
        shown = [demand * factor]
        for label, values, colour, style in series:
            y = _positive(np.asarray(values, dtype=float) * factor)
            if np.isfinite(y).any():
                ax.loglog(f, y, color=colour, linestyle=style, label=label)
                shown.append(y)
        ax.loglog(f, _positive(demand * factor), color="black", linewidth=2.0, label="demand")
        allv = np.concatenate([np.ravel(s) for s in shown])
        allv = allv[np.isfinite(allv) & (allv > 0)]
        if allv.size:
            bottom, top = float(allv.min()) / 2.0, float(allv.max()) * 2.0
        else:
            bottom, top = 1e-3, 1.0
        level = float(np.max(demand * factor)) if demand.size else 0.0
        if level > 0:  # keep the view within 3 decades of the demand
            bottom, top = max(bottom, level * 1e-3), min(top, level * 1e3)
            bottom, top = min(bottom, level / 3.0), max(top, level * 3.0)
        with np.errstate(invalid="ignore"):
            linear = np.fmin(
                _positive(np.asarray(a.current_linear, dtype=float) * factor),
                _positive(np.asarray(a.voltage_linear, dtype=float) * factor),
            )
            saturated = np.fmin(
                _positive(np.asarray(a.current_saturated, dtype=float) * factor),
                _positive(np.asarray(a.voltage_saturated, dtype=float) * factor),
            )
        if np.isfinite(linear).any():
            ax.fill_between(
                f, np.fmin(linear, top), top, where=np.isfinite(linear), color="0.9", linewidth=0, label="non-linear"
            )
        if np.isfinite(saturated).any():
            ax.fill_between(
                f,
                np.fmin(saturated, top),
                top,
                where=np.isfinite(saturated),
                facecolor="0.78",
                edgecolor="0.55",
                hatch="//",
                linewidth=0,
                label="unreachable",
            )
        ax.set_ylim(bottom, top)
        ax.set_xlim(float(f.min()), float(f.max()))
        _log_ticks(ax.xaxis)
        _log_ticks(ax.yaxis)
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(f"amplitude [{unit}]")
        source = "motor" if a.source == "motor" else "drivers"
        ax.set_title(f"Operating area (limits from the {source})")
        _outside_legend(ax)
        return _png(fig)


def step_traces(traces: Sequence, position_unit: str, names: Sequence[str] | None = None) -> bytes:
    """Each step's position over time [s], normalised to its step (0 -> 1), with the 95-105 %
    band, the response time required (vertical line) and the allowed overshoot (horizontal
    line), one colour a step. ``traces``: emaspec.analyses.dynamics_figures.StepTrace list;
    ``names``: each trace's name in the legend (its requirement's identifier), else "step n".
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        if not traces:
            _empty(ax, "no step")
        factor, unit = _position_display(position_unit, [x for t in traces for x in (t.x_from, t.x_to)])
        colours = [f"C{i % 10}" for i in range(len(traces))]
        t_end = max((float(np.max(t.time)) for t in traces if len(t.time)), default=1.0)
        ax.axhspan(0.95, 1.05, color="0.88", linewidth=0, label="95–105 % band")
        for k, (trace, colour) in enumerate(zip(traces, colours, strict=True)):
            size = trace.x_to - trace.x_from
            if size == 0:
                continue
            y = (np.asarray(trace.position, dtype=float) - trace.x_from) / size
            name = _plain(names[k]) if names is not None else f"step {trace.index + 1}"
            label = f"{name}: {_fmt(trace.x_from * factor)} → {_fmt(trace.x_to * factor)} {unit}"
            ax.plot(np.asarray(trace.time, dtype=float), y, color=colour, label=label)
            ax.axvline(trace.response_time, color=colour, linestyle="--", linewidth=1.0)
            if trace.overshoot is not None:
                ax.axhline(1.0 + trace.overshoot, color=colour, linestyle=":", linewidth=1.2)
        if traces:  # legend keys for the requirement lines
            ax.plot([], [], color=_GREY, linestyle="--", linewidth=1.0, label="response time required")
            if any(t.overshoot is not None for t in traces):
                ax.plot([], [], color=_GREY, linestyle=":", linewidth=1.2, label="overshoot allowed")
        ax.set_xlim(0.0, t_end)
        ax.set_xlabel("time [s]")
        ax.set_ylabel("position / step [-]")
        ax.set_title("Step responses of the saturated model")
        _outside_legend(ax)
        return _png(fig)


def pass_region(m, position_unit: str) -> bytes:
    """Where the saturated model meets every requirement over the speed and acceleration limits
    (log axes, V horizontal, A vertical): the region shaded, the requirements that bound it as
    lines, the paper's bounds (eq 8-11) and the least pair marked, with the common-factor line
    k (V_p, A_p) dashed. ``m``: emaspec.analyses.dynamics_figures.PassRegionMap.
    """
    from matplotlib.patches import Patch

    with _style():
        fig = _figure(TALL)
        ax = fig.subplots()
        factor, unit = _position_display(position_unit, [m.paper[0]])  # mm/s for a linear actuator
        v = np.asarray(m.speeds, dtype=float) * factor
        a = np.asarray(m.accelerations, dtype=float) * factor
        ax.set_xscale("log")
        ax.set_yscale("log")
        green = (0.63, 0.85, 0.61)
        together = np.asarray(m.together, dtype=bool)
        if together.any():  # one filled contour (as the boundaries are drawn), not a cell each: a small SVG
            ax.contourf(v, a, together.astype(float), levels=[0.5, 1.5], colors=[green])
        handles = [Patch(facecolor=green, label="every requirement met")]
        for n, (path, mask) in enumerate(m.boundaries):
            colour = f"C{n % 10}"
            if np.ptp(mask.astype(float)) > 0:
                ax.contour(v, a, mask.astype(float), levels=[0.5], colors=[colour], linewidths=1.2)
            handles.append(ax.plot([], [], color=colour, linewidth=1.2, label=_plain(path))[0])
        vp, ap = m.paper[0] * factor, m.paper[1] * factor
        k = np.geomspace(min(v[0] / vp, a[0] / ap), max(v[-1] / vp, a[-1] / ap), 50)
        handles.append(
            ax.plot(k * vp, k * ap, color=_GREY, linestyle="--", linewidth=1.0, label="a common factor k (V_p, A_p)")[0]
        )
        handles.append(
            ax.plot([vp], [ap], marker="o", color="black", linestyle="none", label="paper's bounds (eq 8-11)")[0]
        )
        if m.stated is not None:
            sv, sa = m.stated[0] * factor, m.stated[1] * factor
            handles.append(
                ax.plot([sv], [sa], marker="s", color="tab:blue", linestyle="none", label="stated limits")[0]
            )
        if m.chosen is not None:
            cv, ca = m.chosen[0] * factor, m.chosen[1] * factor
            handles.append(
                ax.plot(
                    [cv],
                    [ca],
                    marker="*",
                    markersize=14,
                    color="tab:red",
                    markeredgecolor="white",
                    linestyle="none",
                    label=f"least pair: {_fmt(cv)} {unit}/s, {_fmt(ca)} {unit}/s²",
                )[0]
            )
        elif m.note:
            _empty(ax, "no pair of limits meets every requirement")
        ax.set_xlim(v[0], v[-1])
        ax.set_ylim(a[0], a[-1])
        ax.grid(True, which="major")
        ax.set_xlabel(f"speed limit V [{unit}/s]")
        ax.set_ylabel(f"acceleration limit A [{unit}/s²]")
        ax.set_title("Pass region of the saturated model (paper fig 7)")
        fig.legend(handles=handles, loc="lower center", ncols=2)
        return _png(fig)


# ---- kinematics: reduction ratio window (fig 16) ----------------------------------------------


def _cell_edges(centres: np.ndarray) -> np.ndarray:
    c = np.asarray(centres, dtype=float)
    if c.size == 1:
        return np.array([c[0] - 0.5, c[0] + 0.5])
    mid = 0.5 * (c[1:] + c[:-1])
    return np.concatenate([[c[0] - (mid[0] - c[0])], mid, [c[-1] + (c[-1] - mid[-1])]])


def ratio_window(w) -> bytes:
    """Peak power [W] over (arm R [mm], initial angle beta_i [deg]), infeasible cells hatched,
    the best (least peak power) point marked; paper fig 16. ``w``: emaspec.analyses.kinematics.RatioWindow.
    """
    from matplotlib.collections import PatchCollection
    from matplotlib.patches import Patch, Rectangle

    with _style():
        fig = _figure()
        ax = fig.subplots()
        arm = np.asarray(w.arm, dtype=float) * 1e3
        angle = np.degrees(np.asarray(w.initial_angle, dtype=float))
        power = np.asarray(w.peak_power, dtype=float)
        feasible = np.asarray(w.feasible, dtype=bool)
        shown = feasible & np.isfinite(power)
        largest = float(np.max(power[shown])) if shown.any() else 0.0
        scale, punit = (1e-3, "kW") if largest >= 1e4 else (1.0, "W")
        data = np.ma.masked_where(~shown.T, power.T * scale)
        xe, ye = _cell_edges(arm), _cell_edges(angle)
        if shown.any():
            mesh = ax.pcolormesh(xe, ye, data, cmap="viridis", shading="flat")
            fig.colorbar(mesh, ax=ax, label=f"peak power [{punit}]", pad=0.01)
            if shown.sum() >= 4 and len(arm) > 1 and len(angle) > 1 and np.ptp(data.compressed()) > 0:
                cs = ax.contour(arm, angle, data, levels=6, colors="white", linewidths=0.6)
                ax.clabel(cs, fontsize=7, fmt="%.0f")
        cells = [
            Rectangle((xe[i], ye[j]), xe[i + 1] - xe[i], ye[j + 1] - ye[j])
            for i in range(len(arm))
            for j in range(len(angle))
            if not shown[i, j]
        ]
        if cells:
            ax.add_collection(PatchCollection(cells, facecolor="0.88", edgecolor="0.45", hatch="///", linewidth=0))
        handles = [Patch(facecolor="0.88", edgecolor="0.45", hatch="///", linewidth=0, label="infeasible")]
        if w.best is not None:
            r, b = w.best
            (star,) = ax.plot(
                [r * 1e3],
                [math.degrees(b)],
                marker="*",
                markersize=14,
                color="tab:red",
                markeredgecolor="white",
                linestyle="none",
                label=rf"least peak power: R = {_fmt(r * 1e3)} mm, $\beta_i$ = {_fmt(math.degrees(b))} deg",
            )
            handles.append(star)
        ax.set_xlim(xe[0], xe[-1])
        ax.set_ylim(ye[0], ye[-1])
        ax.grid(False)
        ax.set_xlabel("arm R [mm]")
        ax.set_ylabel(r"initial angle $\beta_i$ [deg]")
        ax.set_title("Reduction ratio operating window")
        fig.legend(handles=handles, loc="lower center", ncols=len(handles))
        return _png(fig)


# ---- mission: damage over the stroke (fig 17), thermal (fig 22) -------------------------------


def damage_distribution(edges, fatigue, wear, position_unit: str) -> bytes:
    """Fatigue and wear damage a stroke bin, each normalised to its largest bin, over the
    actuator position [mm or deg]; paper fig 17. ``edges`` [m or rad]: one more than the values.
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        e = np.asarray(edges, dtype=float)
        factor, unit = _position_display(position_unit, e)
        x = e * factor
        for values, label, colour, fill in (
            (fatigue, "rolling fatigue", "tab:blue", True),
            (wear, "wear", "tab:orange", False),
        ):
            v = np.asarray(values, dtype=float)
            top = float(np.max(v)) if v.size else 0.0
            norm = v / top if top > 0 else np.zeros_like(v)
            if fill:
                ax.stairs(norm, x, fill=True, color=colour, alpha=0.35, linewidth=0)
            ax.stairs(norm, x, color=colour, linewidth=1.4, label=label)
        ax.set_xlim(float(x[0]), float(x[-1]))
        ax.set_ylim(0.0, 1.08)
        ax.set_xlabel(f"actuator position [{unit}]")
        ax.set_ylabel("damage / largest bin [-]")
        ax.set_title("Damage over the stroke, whole life")
        ax.legend(loc="upper right")
        return _png(fig)


def thermal(time, filtered, step_time=None, step_filtered=None, *, load_unit: str = "N") -> bytes:
    """The filtered square load F^2 over time (minutes or hours) with an optional equivalent
    step's response; paper fig 22. time [s], filtered [N^2 or (N*m)^2]; ``load_unit``: N or N*m.
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        t = np.asarray(time, dtype=float)
        y = np.asarray(filtered, dtype=float)
        step = step_time is not None and step_filtered is not None
        ts = np.asarray(step_time, dtype=float) if step else np.zeros(0)
        ys = np.asarray(step_filtered, dtype=float) if step else np.zeros(0)
        peak = float(np.nanmax(np.concatenate([y, ys]))) if y.size or ys.size else 0.0
        factor, unit = _load_display(load_unit, math.sqrt(peak) if peak > 0 else 0.0)
        span = float(np.nanmax(np.concatenate([t, ts]))) if t.size or ts.size else 0.0
        tf, tunit = _time_display(span)
        ax.plot(t * tf, y * factor**2, color="tab:red", label="mission")
        if step:
            ax.plot(ts * tf, ys * factor**2, color="tab:blue", linestyle="--", label="equivalent step")
            ax.legend(loc="best")
        if span > 0:
            ax.set_xlim(0.0, span * tf)
        ax.set_ylim(bottom=0.0)
        squared = f"({unit})²" if "·" in unit else f"{unit}²"
        ax.set_xlabel(f"time [{tunit}]")
        ax.set_ylabel(f"filtered F² [{squared}]")
        ax.set_title("Filtered square load (motor heating)")
        return _png(fig)


# ---- architecture: technology (fig 18), power rate (fig 20), Van de Straete (fig 19) ----------


def _runs(mask: np.ndarray) -> np.ndarray:
    """``mask`` widened by one sample at each end of its runs, so solid and dotted parts meet."""
    out = mask.copy()
    out[:-1] |= mask[1:]
    out[1:] |= mask[:-1]
    return out


def technology(arch) -> bytes:
    """Motor torque needed [N*m] against motor speed needed [rpm] along each reducer
    technology's ratios (feasible part solid, infeasible dotted), each lightest motor marked,
    and the reference-motor family's max speed over torque (scaling law); paper fig 18.

    The technologies share one torque-speed relation and differ by their ratio ranges, so
    the curves overlap: each is drawn thinner than the one before, on top of it.
    ``arch``: emaspec.analyses.architecture.ArchitectureResult.
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        xs, ys = [], []
        anchor = None  # a scaled motor (torque, max speed) to draw the family's line through
        curves = [t for t in arch.technologies if np.size(t.ratios) > 1]
        widths = {id(t): 1.5 + 4.0 * (len(curves) - 1 - k) / max(1, len(curves) - 1) for k, t in enumerate(curves)}
        for i, tech in enumerate(arch.technologies):
            colour = f"C{i % 10}"
            torque = _positive(tech.torque_needed)
            speed = _positive(np.asarray(tech.speed_needed, dtype=float) * RPM)
            ok = np.asarray(tech.ok, dtype=bool) & np.isfinite(torque) & np.isfinite(speed)
            span = (
                _fmt(tech.min_ratio)
                if tech.max_ratio <= tech.min_ratio
                else f"{_fmt(tech.min_ratio)}–{_fmt(tech.max_ratio)}"
            )
            name = f"{tech.name} (N {span})" + (", suitable" if tech.name == arch.suitable else "")
            lightest = tech.ratio is not None and tech.motor_torque is not None
            mass = f", {_fmt(tech.motor_mass)} kg" if tech.motor_mass is not None else ""
            best = f"{_fmt(tech.motor_torque)} N·m{mass}" if lightest else ""
            xs.append(speed)
            ys.append(torque)
            if torque.size == 1:  # one ratio: one marker, filled where feasible
                ax.loglog(
                    speed,
                    torque,
                    marker="o",
                    markersize=7,
                    linestyle="none",
                    color=colour,
                    markeredgecolor="black" if ok[0] else colour,
                    markerfacecolor=colour if ok[0] else "none",
                    label=f"{name}: {best}" if lightest else f"{name}: infeasible",
                )
            else:
                width = widths[id(tech)]
                good = np.where(ok, torque, np.nan)
                bad = np.where(_runs(~ok), torque, np.nan)
                ax.loglog(
                    speed, good, color=colour, linewidth=width, solid_capstyle="butt", label=name if ok.any() else None
                )
                ax.loglog(
                    speed, bad, color=colour, linestyle=":", linewidth=min(width, 2.0), label=None if ok.any() else name
                )
                if lightest:
                    k = int(np.argmin(np.abs(np.asarray(tech.ratios, dtype=float) - tech.ratio)))
                    ax.loglog(
                        [speed[k]],
                        [tech.motor_torque],
                        marker="o",
                        markersize=5.0 + width,
                        color=colour,
                        markeredgecolor="black",
                        linestyle="none",
                        label=f"lightest {tech.name}: N = {_fmt(tech.ratio)}, {best}",
                    )
            if lightest and anchor is None and tech.motor_speed:
                anchor = (tech.motor_torque, tech.motor_speed * RPM)
        allx = np.concatenate([np.ravel(x) for x in xs]) if xs else np.zeros(0)
        ally = np.concatenate([np.ravel(y) for y in ys]) if ys else np.zeros(0)
        allx, ally = allx[np.isfinite(allx)], ally[np.isfinite(ally)]
        if allx.size and ally.size:
            x0, x1 = float(allx.min()) / 1.5, float(allx.max()) * 1.5
            y0, y1 = float(ally.min()) / 1.5, float(ally.max()) * 1.5
            if anchor is not None:  # Omega_max = Omega_1 (T/T_1)^(-1/3.5) (scaling law)
                t = np.geomspace(y0, y1, 100)
                w = anchor[1] * (t / anchor[0]) ** (-1 / 3.5)
                ax.loglog(w, t, color="black", linewidth=1.0, linestyle="-.", label="motor family: max speed")
            ax.set_xlim(x0, x1)
            ax.set_ylim(y0, y1)
        else:
            _empty(ax, "no technology")
        ax.plot([], [], color=_GREY, linestyle=":", label="infeasible ratios")
        ax.set_xlabel("motor speed needed [rpm]")
        ax.set_ylabel("motor torque needed [N·m]")
        ax.set_title("Reducer technologies")
        _outside_legend(ax)
        return _png(fig)


def power_rate(arch) -> bytes:
    """Power [W] against power rate [W/s], log-log: the motor family along its scaling law and
    the actuator's point (P_m, P_r), where it has one; paper fig 20.
    ``arch``: emaspec.analyses.architecture.ArchitectureResult.
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        p, pr = _positive(arch.family_power), _positive(arch.family_power_rate)
        ax.loglog(pr, p, color="black", label="motor family (scaling law)")
        if arch.power_rate is not None and arch.power_rate > 0 and arch.peak_power > 0:
            ax.loglog(
                [arch.power_rate],
                [arch.peak_power],
                marker="o",
                markersize=8,
                color="tab:red",
                linestyle="none",
                label=f"actuator: $P_m$ = {_si(arch.peak_power, 'W')}, $P_r$ = {_si(arch.power_rate, 'W/s')}",
            )
        ax.set_xlabel("power rate [W/s]")
        ax.set_ylabel("power [W]")
        ax.set_title("Power – power rate")
        ax.legend(loc="upper left")
        return _png(fig)


def _star_range(a, f, v, t_star: float, w_star: float) -> tuple[float, float]:
    """An n* range showing every curve where it meets the motor's limits."""
    cands = [abs(x) / t_star for x in f if x != 0]  # F / n* = T*
    cands += [math.sqrt(abs(x / y)) for x, y in zip(f, a, strict=True) if x != 0 and y != 0]  # |T*| extremum
    cands += [t_star / abs(y) for y in a if y != 0]  # n* a = T*
    vmax = max((abs(x) for x in v), default=0.0)
    if vmax > 0:
        cands.append(w_star / vmax)
    cands = [c for c in cands if math.isfinite(c) and c > 0]
    if not cands:
        return 1e-3, 1e3
    return min(cands) / 10.0, max(cands) * 10.0


def van_de_straete(a, f, v, t_star: float, w_star: float, *, n_star=None) -> bytes:
    """The severe points as curves |T*(n*)| = |n* a + F/n*| over Omega*(n*) = n* |V| (eq 19),
    log-log, with the motor's limits T* = T_max/sqrt(J_m) and W* = sqrt(J_m) w_max; paper fig 19.

    a [rad/s^2], f [N*m], v [rad/s]: the points at the motor side; at most MAX_CURVES curves,
    chosen evenly. ``n_star``: optional (lo, hi) of n* [sqrt(kg*m^2)], else from the data.
    """
    with _style():
        fig = _figure()
        ax = fig.subplots()
        a = np.atleast_1d(np.asarray(a, dtype=float))
        f = np.atleast_1d(np.asarray(f, dtype=float))
        v = np.atleast_1d(np.asarray(v, dtype=float))
        n = a.size
        pick = np.unique(np.round(np.linspace(0, n - 1, min(n, MAX_CURVES))).astype(int)) if n else np.zeros(0, int)
        lo, hi = n_star if n_star is not None else _star_range(a[pick], f[pick], v[pick], t_star, w_star)
        ns = np.geomspace(lo, hi, 300)
        xs, ys = [], []
        for k, i in enumerate(pick):
            torque = _positive(np.abs(ns * a[i] + f[i] / ns))
            speed = _positive(ns * abs(v[i]))
            label = (
                (f"severe points (all {n})" if pick.size == n else f"severe points ({pick.size} of {n})")
                if k == 0
                else None
            )
            ax.loglog(speed, torque, color="tab:blue", alpha=0.45, linewidth=0.9, label=label)
            xs.append(speed)
            ys.append(torque)
        root = r"$\sqrt{\mathrm{kg\,m^2}}$"
        ax.axhline(t_star, color=_BOUND, linewidth=1.6, label=f"motor $T^*$ = {_fmt(t_star)} N·m/{root}")
        ax.axvline(
            w_star, color=_BOUND, linewidth=1.6, linestyle="--", label=f"motor $W^*$ = {_fmt(w_star)} rad/s·{root}"
        )
        allx = np.concatenate([x[np.isfinite(x)] for x in xs] + [np.array([w_star])])
        ally = np.concatenate([y[np.isfinite(y)] for y in ys] + [np.array([t_star])])
        # keep the view near the motor's rectangle: at most 3 decades below and 1 above its limits
        x0, x1 = max(float(allx.min()), w_star * 1e-3), min(float(allx.max()), w_star * 10.0)
        y0, y1 = max(float(ally.min()), t_star * 1e-3), min(float(ally.max()), t_star * 10.0)
        x0, x1 = min(x0, w_star / 2.0) / 1.2, max(x1, w_star * 2.0)
        y0, y1 = min(y0, t_star / 2.0) / 1.2, max(y1, t_star * 2.0)
        ax.fill_between(
            [x0, w_star],
            [t_star, t_star],
            y0,
            color="tab:green",
            alpha=0.12,
            linewidth=0,
            label="within the motor's limits",
        )
        ax.set_xlim(x0, x1)
        ax.set_ylim(y0, y1)
        ax.set_xlabel(r"normalised speed $\Omega^* = n^* |V|$ [rad/s·$\sqrt{\mathrm{kg\,m^2}}$]")
        ax.set_ylabel(r"normalised load $|T^*|$ [N·m/$\sqrt{\mathrm{kg\,m^2}}$]")
        ax.set_title("Van de Straete diagram")
        _outside_legend(ax)
        return _png(fig)


# ---- rainflow: load spectrum and matrix (ASTM E1049-85 counts of the reduced document) --------


def _plain(text: str) -> str:
    """Free text (a profile id, a phase name) as matplotlib shows it literally, on one line: ``$``
    starts mathtext, and a legend hides a label that starts with ``_`` (a zero-width space first)."""
    text = " ".join(str(text).split()).replace("$", r"\$")
    return "\u200b" + text if text.startswith("_") else text


def load_spectrum(load, stroke, load_unit: str, position_unit: str) -> bytes:
    """Cumulative cycles (at least a range, log) against the range: load above, stroke below.

    ``load``, ``stroke``: [(label, range_edges, spectrum, width)], the life first (drawn black,
    thicker), then the phases; range_edges [N, N*m, m or rad] the 33 edges k w of the count,
    spectrum[k] the cycles whose range is at least range_edges[k] (the reduced document's
    CycleCount.spectrum, already times the flights over the life). Drawn as steps from each
    edge: the count is known at the edges only (bin resolution). Bins without cycles are left
    out (a log axis).
    """
    with _style():
        fig = _figure(TALL)
        ax_l, ax_s = fig.subplots(2, 1)
        for ax, series, what in ((ax_l, load, "load"), (ax_s, stroke, "stroke")):
            largest = max((float(e[-1]) for _, e, _, _ in series), default=0.0)
            if what == "load":
                factor, unit = _load_display(load_unit, largest)
            else:
                factor, unit = _position_display(position_unit, [largest])
            top = 0.0
            for i, (label, edges, spectrum, _w) in enumerate(series):
                x = np.asarray(edges, dtype=float)[:-1] * factor
                y = np.asarray(spectrum, dtype=float)
                keep = y > 0
                if not keep.any():
                    continue
                n = int(np.nonzero(keep)[0][-1]) + 1  # up to the largest range counted
                xs = np.append(x[:n], x[n - 1] + (x[1] - x[0] if x.size > 1 else 0.0))
                ys = np.append(y[:n], y[n - 1])
                top = max(top, float(xs[-1]))
                life = i == 0
                ax.step(
                    xs,
                    ys,
                    where="post",
                    color="black" if life else f"C{(i - 1) % 10}",
                    linewidth=2.0 if life else 1.0,
                    label=_plain(label),
                )
            ax.set_yscale("log")
            if top > 0:
                ax.set_xlim(0.0, top)
            ax.set_xlabel(f"{what} range [{unit}]")
            ax.set_ylabel("cycles at least the range [-]")
            if ax.get_legend_handles_labels()[0]:
                ax.legend(loc="upper right")
        ax_l.set_title("Load spectrum over the life (rainflow, ASTM E1049-85)")
        return _png(fig)


def rainflow_matrix(cells, range_edges, mean_edges, unit_si: str, what: str = "load") -> bytes:
    """The rainflow matrix over the life: cycles (log colour) by range and mean of the load or the stroke.

    ``cells``: [[range bin, mean bin, cycles]] (the reduced document's non-zero cells);
    ``range_edges``, ``mean_edges``: the 33 bin edges of each axis [N or N*m for the load, m
    or rad for the stroke: ``unit_si``]. The view spans the bins that hold cycles (the edges
    are those of the document; empty bins white).
    """
    from matplotlib.colors import LogNorm

    with _style():
        fig = _figure()
        ax = fig.subplots()
        re_, me = np.asarray(range_edges, dtype=float), np.asarray(mean_edges, dtype=float)
        largest = max(float(re_[-1]), float(np.max(np.abs(me))))
        if what == "load":
            factor, unit = _load_display(unit_si, largest)
        else:
            factor, unit = _position_display(unit_si, [largest])
        grid = np.full((re_.size - 1, me.size - 1), np.nan)
        for i, j, n in cells:
            grid[int(i), int(j)] = float(n)
        held = np.argwhere(np.isfinite(grid))
        if held.size:
            r1 = int(held[:, 0].max()) + 1
            m0, m1 = int(held[:, 1].min()), int(held[:, 1].max()) + 1
            values = grid[np.isfinite(grid)]
            mesh = ax.pcolormesh(
                me * factor,
                re_ * factor,
                np.ma.masked_invalid(grid),
                norm=LogNorm(vmin=float(values.min()), vmax=float(values.max())),
                cmap="viridis",
                edgecolors="face",
                linewidth=0,
            )
            fig.colorbar(mesh, ax=ax, label="cycles over the life [-]", pad=0.01)
            ax.set_xlim(float(me[m0] * factor), float(me[m1] * factor))
            ax.set_ylim(0.0, float(re_[r1] * factor))
        mean = "mean load" if what == "load" else "mean position"
        ax.set_xlabel(f"{mean} [{unit}]")
        ax.set_ylabel(f"{what} range [{unit}]")
        ax.set_title(f"Rainflow matrix of the actuator {what} over the life (ASTM E1049-85)")
        return _png(fig)
