"""The optimiser's constraints as a reader wants them: name, value and limit in their units,
g and whether it holds (``simmount optimize``'s text output)."""

from __future__ import annotations

KIND_TEXT = {"deflection_m": ("deflection", "mm", 1e3), "compression_strain": ("compression strain", "%", 100.0),
             "shear_strain": ("shear strain", "%", 100.0)}
ACTIVE = 1e-3  # |g| below this: the constraint is active (the optimum sits on it)


def constraint_line(key: str, g: float, value: float) -> str:
    """``"<case>/<mount>/<kind>"`` with its (g, value) → one readable line."""
    parts = key.split("/")
    kind = parts[-1]
    what, unit, scale = KIND_TEXT.get(kind, (kind.replace("_", " "), "", 1.0))
    where = " / ".join(parts[:-1])
    limit = value / (1.0 + g) if 1.0 + g != 0 else float("nan")
    state = "VIOLATED" if g > 0 else ("satisfied, active" if abs(g) < ACTIVE else "satisfied")
    return (f"  {where + ' ' + what:<40} {scale * value:10.4g} {unit:<2} limit {scale * limit:8.4g} {unit:<2} "
            f"g = {g:+.2e}  {state}")


def constraints_text(case: int, constraints: dict, top: int = 5) -> str:
    """The ``top`` constraints closest to (or past) their limits, worst first."""
    if not constraints:
        return f"case {case}: no constraints"
    items = sorted(constraints.items(), key=lambda kv: -kv[1][0])
    n_bad = sum(1 for _, (g, _) in items if g > 0)
    head = (f"case {case}: constraints (g = value / limit - 1, <= 0 holds): {len(items)}, "
            f"{n_bad} violated; the {min(top, len(items))} closest to their limits:")
    return "\n".join([head] + [constraint_line(k, g, v) for k, (g, v) in items[:top]])
