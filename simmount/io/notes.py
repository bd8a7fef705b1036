"""Notes the frequency-domain commands (and ``static``, linear too) print about what they leave out
of a scenario."""

from __future__ import annotations


def frequency_domain_notes(sc) -> list:
    """One line per thing of ``sc`` that a frequency-domain command ignores (empty if none)."""
    stops = [name for name, nl in (getattr(sc, "nonlinear", None) or {}).items() if nl is not None and nl.any()]
    if not stops:
        return []
    return [f"the nonlinear stops of {', '.join(stops)} ([[mounts]] nonlinear) are ignored here: this command "
            "uses the linear mount rates; `simmount run` includes them"]
