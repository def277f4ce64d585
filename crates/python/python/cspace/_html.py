"""The HTML a notebook shows for a ``Scene``, ``Plan`` or ``Roadmap``: its picture (drawn by
``cspace.plot`` when matplotlib is installed) above a table of what it is. Without matplotlib
the table alone, so a notebook never falls back to a bare repr line."""

from __future__ import annotations

import base64
import html
from typing import Any, List, Tuple


def _angles(q: Any) -> str:
    return "[" + ", ".join(f"{float(a):.4f}" for a in q) + "]"


def _facts(obj: Any) -> List[Tuple[str, str]]:
    from ._cspace import Plan, Roadmap, Scene

    if isinstance(obj, Scene):
        rows = [
            ("scene", obj.name),
            ("arm", f"{obj.dof} links {_angles(obj.links)} m from {_angles(obj.base)}, "
                    f"{obj.convention} angles"),
            ("obstacles", str(obj.obstacle_count)),
        ]
        if obj.start is not None:
            goal = (_angles(obj.goal) if obj.goal is not None
                    else f"end effector at {_angles(obj.goal_point)}")
            rows.append(("query", f"{_angles(obj.start)} → {goal}"))
        return rows
    if isinstance(obj, Plan):
        stats = obj.stats
        rows = [
            ("planner", obj.planner),
            ("path", f"{len(obj)} waypoints, {obj.length:.4f} rad "
                     f"({obj.length_before_smoothing:.4f} before smoothing)"),
        ]
        for key in ("nodes", "edges", "build_ms", "query_ms", "smooth_ms"):
            if key in stats:
                value = stats[key]
                rows.append((key, f"{value:.3f}" if isinstance(value, float) else str(value)))
        if obj.scene is not None:
            rows.insert(0, ("scene", obj.scene.name))
        return rows
    if isinstance(obj, Roadmap):
        return [
            ("scene", obj.scene.name),
            ("roadmap", f"{obj.planner}, {obj.edge_mode} edges"),
            ("graph", f"{obj.node_count} nodes, {obj.edge_count} edges, "
                      f"{obj.component_count} components"),
        ]
    raise TypeError(f"no notebook view for {type(obj).__name__}")


def repr_html(obj: Any) -> str:
    """``obj``'s picture (a PNG inlined as a data URL) and its table, as one HTML block."""
    picture = ""
    png = obj._repr_png_()
    if png:
        data = base64.b64encode(png).decode("ascii")
        alt = html.escape(repr(obj), quote=True)
        picture = f'<img src="data:image/png;base64,{data}" alt="{alt}"/>'
    rows = "".join(
        f'<tr><th style="text-align:left">{html.escape(k)}</th>'
        f'<td style="text-align:left">{html.escape(v)}</td></tr>'
        for k, v in _facts(obj)
    )
    return f'<div class="cspace">{picture}<table>{rows}</table></div>'
