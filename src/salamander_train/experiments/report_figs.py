"""The report's sections that come with figures: training curves (Fig. "rwd"), phases under the
backward command (Fig. "cov"), diagonal gaits (Fig. "symm"), trajectories and transitions (Figs.
"traj", "phase").

Each section draws its figures from the records (experiment_figures) and quotes the numbers that
experiment_analysis derives from the same arrays.
"""

import numpy as np

from salamander_train.experiments import analysis, tables
from salamander_train.experiments import figures as draw
from salamander_train.experiments import paper_values as pv
from salamander_train.experiments.data import Record
from salamander_train.experiments.text import causes, compare, missing_note, sentences

Groups = dict[str, list[Record]]


def _first(groups: Groups, method: str) -> Record | None:
    """The lowest-seed record of `method`: figures show one run, tables pool all seeds."""
    return groups[method][0] if method in groups else None


def curves_section(groups: Groups, figs: draw.FigureDir) -> str:
    def c(method: str, tag: str, label: str) -> analysis.Curve | None:
        r = _first(groups, method)
        return analysis.curve(r, tag, label) if r else None

    ours, ours_nc = c("ours", "Episode/total", "Ours"), c("ours", "Episode/no_coverage", "Ours (-Cov.)")
    wo_cov, wo_aug = c("wo_cov", "Episode/total", "w/o Cov."), c("wo_aug", "Episode/total", "w/o Aug.")
    draw.curves_figure([("(a) coverage reward ablation", [x for x in (ours, ours_nc, wo_cov) if x]),
                        ("(b) symmetry augmentation ablation", [x for x in (ours, wo_aug) if x])],
                       figs.path("curves.png"))
    text = [f"The paper: after convergence Ours (-Cov.) lies about {pv.PAPER_CURVE_GAP_COV:g} reward "
            f"units above w/o Cov., and Ours about {pv.PAPER_CURVE_GAP_AUG:g} units above w/o Aug. Curves "
            "here are Episode/total (the trained reward summed over an episode) and, for Ours (-Cov.), "
            "Episode/no_coverage of the Ours run, against training episodes, smoothed over the paper's "
            f"{pv.PAPER_CURVE_WINDOW_EPISODES} episodes (trailing window). "
            + missing_note(groups, ("ours", "wo_cov", "wo_aug"))]
    for a, b, paper in ((ours_nc, wo_cov, pv.PAPER_CURVE_GAP_COV), (ours, wo_aug, pv.PAPER_CURVE_GAP_AUG)):
        if a and b:
            end = min(a.episodes[-1], b.episodes[-1])
            gap = a.at(end) - b.at(end)
            text.append(f"Measured at episode {end:,.0f} (end of the shorter run): {a.label} "
                        f"{a.at(end):.2f}, {b.label} {b.at(end):.2f}, a gap of {gap:.2f}, "
                        f"{compare(gap, paper, 'larger', 'smaller')} than the paper's {paper:g}.")
    shown = [r for r in (_first(groups, m) for m in ("ours", "wo_cov", "wo_aug")) if r]
    return "\n\n".join(["## 4. Training reward curves (Fig. \"rwd\")",
                        figs.link("curves.png", "training curves"), sentences(text), causes(shown, None, [])])


def coverage_section(groups: Groups, figs: draw.FigureDir) -> str:
    head = "## 5. Phases under the backward command (Fig. \"cov\")"
    pairs = draw.available([("Ours", _first(groups, "ours")), ("w/o Cov.", _first(groups, "wo_cov"))])
    text = [f"The paper: under the backward command the legs of Ours span {pv.PAPER_LEG_SPAN_OURS}, those "
            f"of w/o Cov. {pv.PAPER_LEG_SPAN_WO_COV}. Range here = the smallest arc holding every phase "
            f"sample in the second half of the first {draw.COV_SECONDS:g} s of gait {draw.COV_GAIT}. "
            + missing_note(groups, ("ours", "wo_cov"))]
    if not pairs:
        return "\n\n".join([head, sentences(text)])
    draw.coverage_figure(pairs, figs.path("coverage_backward.png"))
    spans = {label: analysis.phase_spans(r, draw.COV_GAIT, draw.COV_SECONDS) for label, r in pairs}
    rows = [[label] + [f"{s / np.pi:.2f} π" for s in arcs] for label, arcs in spans.items()]
    legs = {label: float(arcs[:4].mean()) for label, arcs in spans.items()}
    text.append("Measured mean leg range: " + ", ".join(f"{k} {v / np.pi:.2f} π" for k, v in legs.items())
                + ".")
    if len(legs) == 2:
        word = compare(legs["Ours"], legs["w/o Cov."], "wider", "narrower")
        text.append(f"The legs of Ours sweep a {word} range than those of w/o Cov.")
    earned = {label: analysis.curve_mean(r, "Episode/coverage", analysis.LAST_UPDATES) for label, r in pairs}
    if all(np.isfinite(v) for v in earned.values()):
        text.append("Over all commands, the unweighted coverage term summed per training episode "
                    f"(mean of the last {-analysis.LAST_UPDATES.start} updates): "
                    + ", ".join(f"{k} {v:.1f}" for k, v in earned.items())
                    + "; the leg range above is the backward command alone.")
    return "\n\n".join([head, figs.link("coverage_backward.png", "phases, backward command"),
                        tables.table(["method", "LF", "LH", "RF", "RH", "S"], rows), sentences(text)])


def _diagonal_rows(groups: Groups, method: str) -> tuple[list[list[str]], tuple[float, float, float]]:
    """Table rows of gaits 11-14 and (mean deviation, spread over the gaits, mean |yaw rate|)."""
    rs = groups[method]
    ang = [analysis.metric(rs, "deviation", g, "deviation_angle_deg") for g in draw.DIAGONAL_GAITS]
    yaw = [analysis.metric(rs, "deviation", g, "yaw_rate_rps") for g in draw.DIAGONAL_GAITS]
    rows = [[tables.label(method, groups), str(g), tables.pm(a), tables.pm(y, 4)]
            for g, a, y in zip(draw.DIAGONAL_GAITS, ang, yaw, strict=True)]
    means = np.array([a["mean"] for a in ang])
    return rows, (float(means.mean()), float(means.std()), float(np.mean([abs(y["mean"]) for y in yaw])))


def symmetry_section(groups: Groups, figs: draw.FigureDir) -> str:
    pairs = draw.available([("w/o Aug.", _first(groups, "wo_aug")), ("Ours", _first(groups, "ours"))])
    text = ["The paper: without augmentation gaits 13 and 14 deviate from the diagonal and the heading "
            "turns; with it all four diagonal gaits move along the diagonal without heading rotation and "
            "look alike under the mirror symmetries. " + missing_note(groups, ("ours", "wo_aug"))]
    rows, summary = [], {}
    for m in ("wo_aug", "ours"):
        if m in groups:
            more, summary[m] = _diagonal_rows(groups, m)
            rows += more
    for m, (mean, spread, yaw) in summary.items():
        text.append(f"Measured ({tables.label(m, groups)}): mean deviation angle {mean:.2f}°, spread over "
                    f"the four gaits (std of their means) {spread:.2f}°, mean |yaw rate| {yaw:.4f} rad/s.")
    if len(summary) == 2:
        (ma, sa, ya), (mo, so, yo) = summary["wo_aug"], summary["ours"]
        text.append(f"With augmentation the deviation is {compare(mo, ma, 'higher', 'lower')}, the spread "
                    f"{compare(so, sa, 'wider', 'narrower')} and the heading drift "
                    f"{compare(yo, ya, 'larger', 'smaller')} than without.")
    for m, (mean, _, yaw) in summary.items():
        duration = float(groups[m][0].eval_deviation["duration_s"])
        turned = float(np.degrees(yaw * duration))
        text.append(f"{tables.label(m, groups)}: a yaw rate of {yaw:.4f} rad/s turns the heading by "
                    f"{turned:.1f}° over the {duration:g} s rollout; on a steady turn the net displacement "
                    f"deviates by half of that, {turned / 2:.1f}°, against the measured {mean:.1f}°.")
    parts = ["## 6. Diagonal gaits 11–14 with and without augmentation (Fig. \"symm\")"]
    if pairs:
        draw.symmetry_figure(pairs, figs.path("symmetry_diagonal.png"))
        parts.append(figs.link("symmetry_diagonal.png", "diagonal gaits"))
    head = ["method", "gait", "deviation angle [°]", "yaw rate [rad/s]"]
    return "\n\n".join(parts + [tables.table(head, rows), sentences(text)])


def behaviour_section(groups: Groups, figs: draw.FigureDir) -> str:
    head = "## 7. Seven-category trajectories and gait transitions of Ours (Figs. \"traj\", \"phase\")"
    r = _first(groups, "ours")
    if r is None:
        return head + "\n\n" + missing_note(groups, ("ours",))
    draw.trajectories_figure(r, figs.path("trajectories.png"))
    parts = [head, figs.link("trajectories.png", "trajectories")]
    ok = r.eval_deviation["success"]
    n, failed = len(ok["gaits"]), ok["failed_gaits"]
    sequence = " → ".join(map(str, r.arrays["sequence"]))
    text = ["The paper: the robot follows all 22 commands, with centrally symmetric trajectories within "
            f"each category, and walks with an approximate {pv.PAPER_GAIT_PERIOD_S:g} s gait period "
            f"through the transitions {sequence} ({pv.PAPER_TRANSITION_SEGMENT_S:g} s each, physical robot).",
            f"Measured (`{r.path.name}`, deviation protocol): {n - len(failed)} of {n} gaits meet the "
            "project's success bar (src/salamander_train/success.py)"
            + (f"; failing: {', '.join(map(str, failed))}." if failed else ".")]
    periods = analysis.segment_periods(r)
    if periods:
        draw.transitions_figure(r, figs.path("transitions.png"))
        parts.append(figs.link("transitions.png", "gait transitions"))
        text.append("Leg rotation period in the switching rollout (2π / the four legs' mean net phase "
                    "advance rate over the second half of each segment; long where legs oscillate rather "
                    "than rotate): " + ", ".join(f"gait {g} {p:.1f} s" for g, p in periods) + ".")
        near = sum(abs(p - pv.PAPER_GAIT_PERIOD_S) <= 0.5 * pv.PAPER_GAIT_PERIOD_S for _, p in periods)
        text.append(f"{near} of {len(periods)} segments are within ±50 % of the paper's "
                    f"{pv.PAPER_GAIT_PERIOD_S:g} s.")
    return "\n\n".join(parts + [sentences(text)])
