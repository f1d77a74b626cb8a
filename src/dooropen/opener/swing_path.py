"""The swing's base path and its timing (`swing.swing_door`).

The hand holds the leaf's edge and goes round the leaf's arc about the hinge; the base's
heading stays constant and its reference is the hand less where the hand is in front of it
(`hand_rel`). With the hand moving on a straight line in front of the base, the base's path
bows out like the leaf's arc; under `thesis` the base's speed cap sets the swing's pace (the
leaf turns at ~0.18 rad/s of its 0.45 cap), so the arm taking up part of that bow (the base
on a straighter path between the same two ends) shortens the swing. How much the arm can
take up is the servo's dry run's to say (`swing.swing_reach`).

The swing's ramps are timed by the base's and the leaf's own peak rates on this swing
(`swing_timing`), never above the profile's caps.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np
import pinocchio as pin

from dooropen.opener.carry import ramp_time, rotation_about, timing

__all__ = [
    "MAX_LEAF_ACC",
    "STRAIGHT",
    "STRAIGHT_MARGIN",
    "SWING_RAMP_S",
    "base_plan",
    "hand_in_base",
    "hand_rel",
    "linear",
    "path_length",
    "swing_timing",
]

#: Shares of the base path's bow the arm may take up (`hand_rel`): the first the servo's dry
#: run follows all the way (`swing.swing_reach`), and with `STRAIGHT_MARGIN` more, is taken
#: (none if none: the bowed path). Measured on two `thesis` pull doors: the dry run follows
#: up to 0.7-0.8; 0.5 shortens the base path by three quarters of what a straight one would
#: (the bow's excess length goes with the square of what is left of it).
STRAIGHT = (0.5, 0.25)
#: The dry run must follow this much more of the bow too [share] (the leaf's pull on the
#: hand and the hinge estimate's error need some of the arm's reach).
STRAIGHT_MARGIN = 0.2
#: The leaf's fastest angular acceleration on the swing's ramps [rad/s²]: that of `fast`'s
#: swings before the ramps were timed by the base's own peak speed (`swing.MAX_RATE` reached on a
#: cosine ramp of 1.17 s), at which the leaf was not lost.
MAX_LEAF_ACC = 0.6
#: The swing's ramps last this long at least [s] (`carry.RAMP_S` for the other carries).
SWING_RAMP_S = 0.25


def hand_rel(
    hand0: np.ndarray,
    rel0: np.ndarray,
    rel1: np.ndarray,
    p: np.ndarray,
    k: np.ndarray,
    sweep: float,
    straight: float = 0.0,
) -> Callable[[float], np.ndarray]:
    """Where the hand is in front of the base (planar, in the base's frame at the start) at
    share u (0-1) of the swing, the base's heading constant.

    `straight` = 0: the hand moves on the straight line from `rel0` to `rel1` in front of the
    base, so the base's path bows out like the leaf's arc; 1: the base goes on the straight
    line between the same two ends and the arm takes up the arc's bow (a shorter base path:
    under `thesis` the base's speed cap sets the swing's pace); between: that share of the
    bow.

    Args:
        hand0: The hand's position at the start, in the base's frame at the start [m].
        rel0: The hand in the base's frame at the start (planar) [m].
        rel1: ... at the end [m].
        p: A point of the hinge axis, in the base's frame at the start [m]. k: Its
            direction (positive opens).
        sweep: Angle the leaf turns [rad].
        straight: Share of the base path's bow taken up by the arm (0-1).
    """
    line = linear(rel0, rel1)
    if straight == 0.0:
        return line
    b0 = hand0[:2] - rel0
    b1 = rotation_about(p, k, sweep).act(hand0)[:2] - rel1

    def rel(u: float) -> np.ndarray:
        lin = line(u)
        bow = rotation_about(p, k, u * sweep).act(hand0)[:2] - lin - ((1 - u) * b0 + u * b1)
        return lin + straight * bow

    return rel


def base_plan(
    hand0: np.ndarray,
    rel_at: Callable[[float], np.ndarray],
    p: np.ndarray,
    k: np.ndarray,
    sweep: float,
    yaw: float,
    n: int = 60,
) -> np.ndarray:
    """The base's planar reference positions (n, 2) along the sweep, in odom.

    Args:
        hand0: The hand's position at the start, in odom [m].
        rel_at: The hand in the base's frame at share u of the swing (`hand_rel`) [m].
        p: A point of the hinge axis in odom [m]. k: Its direction (positive opens).
        sweep: Angle the leaf turns [rad].
        yaw: The base's constant heading [rad].
        n: Samples.
    """
    c, s = math.cos(yaw), math.sin(yaw)
    R2 = np.array([[c, -s], [s, c]])
    out = np.empty((n, 2))
    for i, u in enumerate(np.linspace(0.0, 1.0, n)):
        h = rotation_about(p, k, u * sweep).act(hand0)
        out[i] = h[:2] - R2 @ rel_at(float(u))
    return out


def hand_in_base(
    T_bh0: pin.SE3,
    p: np.ndarray,
    k: np.ndarray,
    sweep: float,
    rel_at: Callable[[float], np.ndarray],
    u: float,
) -> pin.SE3:
    """The hand's goal in the base's frame at share `u` of the swing (the base's heading is
    constant, so the base frame only translates; everything in the starting base frame).

    Args:
        T_bh0: The hand's grasp in the base frame at the start.
        p: A point of the hinge axis [m]. k: Its direction (positive opens).
        sweep: Angle the leaf turns [rad].
        rel_at: The hand's planar position in front of the base at share u (`hand_rel`) [m].
        u: Share of the swing, 0–1.
    """
    T = rotation_about(p, k, u * sweep) * T_bh0
    base = np.array([*(T.translation[:2] - rel_at(u)), 0.0])
    return pin.SE3(T.rotation, T.translation - base)


def linear(rel0: np.ndarray, rel1: np.ndarray) -> Callable[[float], np.ndarray]:
    """The hand on the straight line from `rel0` to `rel1` in front of the base (`hand_rel`
    with `straight` 0: the bowed base path)."""
    return lambda u: (1 - u) * rel0 + u * rel1


def path_length(plan: np.ndarray) -> float:
    """Length [m] of the polyline `plan` (n, 2)."""
    return float(np.sum(np.linalg.norm(np.diff(plan, axis=0), axis=1)))


def swing_timing(
    length: float, sweep: float, v_max: float, rate: float, acc: float
) -> tuple[float, float]:
    """Duration [s] and ramp share (`carry.profile`) of a swing whose base goes `length` [m]
    at no more than `v_max` [m/s] while the leaf turns `sweep` [rad] at no more than
    `rate` [rad/s] (`carry.timing`): each cosine ramp as short as the base's acceleration cap `acc`
    [m/s²] (its `carry.ACC_SHARE`) allows at the base's own peak speed on this swing (below
    `v_max` where the leaf sets the pace), and the leaf's angular acceleration `MAX_LEAF_ACC`,
    at least `SWING_RAMP_S`."""
    t_cap = max(length / v_max, abs(sweep) / rate, 1e-3)
    v_peak, w_peak = length / t_cap, abs(sweep) / t_cap
    ramp_s = max(ramp_time(v_peak, acc, least=SWING_RAMP_S), math.pi / 2 * w_peak / MAX_LEAF_ACC)
    return timing(((length, v_max), (sweep, rate)), ramp_s, 1.0)
