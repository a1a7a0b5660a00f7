"""What a team can reach at all: the fastest prey whose ring can be held (docs/model.md,
"Faster than the team").

Capture needs every pursuer within the tolerances of its slot (``|r_i - r0| <= capture_tol_r``,
``|beta_i - phi_i| <= capture_tol_beta``) at ``capture_hold_steps`` consecutive steps, a span
of ``T = (capture_hold_steps - 1) dt``. The slots' bearings are fixed (eq. 1), so a slot moves
with the prey. Over a span ``T`` a prey of speed ``v_p`` whose turn rate is at most
``omega = prey_omega_max`` moves at least ``v_p T sinc(omega T / 2)`` along its heading at the
middle of the span (turning at the bound all the way is the shortest; a span longer than half
a turn, ``pi / omega``, is bounded on half a turn), while a pursuer moves at most ``v_max T``;
both of its positions relative to the slot lie in the tolerance region, whose diameter is
``D``. So a ring can be held only if ``v_p T sinc(omega T / 2) - v_max T <= D``, unless a
contact (a wall, an obstacle) slows the prey. With the defaults (``T`` = 1 s, ``D`` = 2.82 m,
1 rad/s, 20 m/s) that is ``v_p <= 23.8`` m/s.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:  # the configuration stands above; it is only named in annotations
    from hunting_env.config import HuntingConfig


def tolerance_diameter(cfg: HuntingConfig) -> float:
    """The largest distance between two points of a slot's tolerance region
    ``{(r, beta): |r - r0| <= tol_r, |beta - phi| <= tol_beta}``."""
    inner, outer = max(cfg.r0 - cfg.capture_tol_r, 0.0), cfg.r0 + cfg.capture_tol_r
    spread = min(2.0 * cfg.capture_tol_beta, math.pi)
    across = 2.0 * outer * math.sin(spread / 2.0)
    diagonal = math.sqrt(inner**2 + outer**2 - 2.0 * inner * outer * math.cos(spread))
    return max(across, diagonal, 2.0 * cfg.capture_tol_r)


def ring_hold_speed_bound(cfg: HuntingConfig) -> float:
    """The highest speed of a freely running prey (no contact) at which the slowest pursuer
    can stay in its slot's tolerance region for the capture's hold (the module's bound);
    ``inf`` where capture needs a single step."""
    span = (cfg.capture_hold_steps - 1) * cfg.dt
    if span <= 0.0:
        return math.inf
    omega = cfg.prey_omega_max
    if omega > 0.0:  # beyond half a turn the prey can come back: bound a part of the span
        span = min(span, math.pi / omega)
    half_turn = omega * span / 2.0
    along = span * (math.sin(half_turn) / half_turn if half_turn > 0.0 else 1.0)
    speeds = [max(abs(cfg.v_min), v_max) for v_max in cfg.pursuer_limits[:, 2]]
    return (tolerance_diameter(cfg) + min(speeds) * span) / along


__all__ = ["ring_hold_speed_bound", "tolerance_diameter"]
