"""Every number of the closed-loop operator and of the task, each with its source.

"brief" marks a figure given by the project's brief of the experiment; "assumed" marks a
figure this project chose, with the reasoning beside it (docs/experiment.md discusses each).
The tracking (noise, latency, rate, outliers, dropouts) and the reach (duration, bow, rest,
undershoot) come from the simulated operator's `afford.intent.operator.OperatorParams`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

from afford.intent.operator import OperatorParams

Range = tuple[float, float]
ARCSEC = math.pi / (180.0 * 3600.0)  # [rad]


@dataclass(frozen=True)
class TaskParams:
    """The success rule: the gripper at the grasp point, held, then closed.

    Attributes:
        lateral_tol: largest distance of the gripper from the grasp axis [m]. Assumed: half
            the free space between the paper's open fingers and the lid's knob, (60 − 30) / 2 mm
            for fingers set about 60 mm apart around a knob about 30 mm across.
        height_tol: largest distance from the grasp height along the axis [m]. Assumed: half
            a knob about 30 mm tall: the finger pads must overlap the knob.
        dwell: time the gripper must stay within both tolerances before the operator closes
            it [s]. Assumed: about one visual reaction time of "it is there" before acting.
        time_limit: a trial not done by then is a failure [s]. Brief: 20 s.
    """

    lateral_tol: float = 0.015
    height_tol: float = 0.015
    dwell: float = 0.3
    time_limit: float = 20.0


@dataclass(frozen=True)
class LoopParams:
    """The operator steering the gripper by watching it.

    Attributes:
        reaction: delay between what the operator sees and the correction it triggers [s].
            Brief: 150-250 ms (Keele & Posner 1968; Carlton 1981: visual corrections of an
            aimed movement take ~135-260 ms).
        sdn: signal-dependent motor noise: each sub-movement's endpoint scatters per axis
            with SD = sdn · amplitude / duration [s] (noise proportional to speed: Meyer et
            al. 1988's S = K·D/T; Harris & Wolpert 1998). 0.033 s gives the simulated
            operator's 1 cm aim scatter (van Beers et al. 2004) for a 0.3 m reach in 1 s.
        correction_duration: duration of a corrective sub-movement [s] (Meyer et al. 1988,
            as the simulated operator's corrections: 0.25-0.4 s).
        gain: fraction of the seen error a correction removes (1: aims at the target).
        criterion: the operator corrects a seen error above this fraction of the task's
            tolerance. Assumed 0.5: people aim at the middle of what they are asked to hit.
        window: the operator judges the gripper's position averaged over this much of what
            they saw [s]. Assumed: 0.1 s, three Kinect frames, about a visual fixation's
            integration of a jittering target.
        eye: the operator's eye in the robot's base frame [m]. Assumed: standing beside the
            robot, facing its way (the torso frame is the base frame, paper III-C), eyes 0.8 m
            above the table.
        stereo: depth (along the line of sight) discrimination angle [rad]. 40 arcsec: the
            usual bound of normal clinical stereoacuity (Randot, Titmus); the depth SD is
            d² · stereo / ipd at distance d.
        ipd: interpupillary distance [m] (Dodgson 2004: mean adult 63 mm).
        acuity: position discrimination across the line of sight [rad]: 1 arcmin (visual
            acuity 20/20), SD = d · acuity.
        speed_blur: extra visual position SD per unit of the gripper's seen speed [s].
            Assumed 0.02 s: a moving target is located less well (brief: visual noise
            proportional to speed); small, because the operator looks when it has stopped.
        knows_latency: the operator waits this fraction of the true tracking latency after
            their own movement ends before looking (a practised operator has learnt the
            system's lag; the paper's single subject trained on it). Assumed 1.
        excursion: the leave-the-funnel condition's withdrawal: (lateral, up) [m].
            Assumed 0.15 m sideways (past the funnel's 0.10 m radius) and 0.10 m up.
        excursion_duration: its duration [s] (a reach of that size, OperatorParams).
    """

    reaction: Range = (0.15, 0.25)
    sdn: float = 0.033
    correction_duration: Range = (0.25, 0.40)
    gain: float = 1.0
    criterion: float = 0.5
    window: float = 0.1
    eye: tuple[float, float, float] = (-0.2, 0.6, 0.75)
    stereo: float = 40.0 * ARCSEC
    ipd: float = 0.063
    acuity: float = 60.0 * ARCSEC
    speed_blur: float = 0.02
    knows_latency: float = 1.0
    excursion: tuple[float, float] = (0.15, 0.10)
    excursion_duration: Range = (0.5, 0.7)


@dataclass(frozen=True)
class ExperimentParams:
    """The whole experiment's fixed numbers (the operator, the task, the control rate)."""

    task: TaskParams = field(default_factory=TaskParams)
    loop: LoopParams = field(default_factory=LoopParams)
    operator: OperatorParams = field(default_factory=OperatorParams)
    dt: float = 0.01  # [s] control period: the paper's joint position mode at 100 Hz
    max_gap: float = 0.1  # [s] older last sample than this: a tracking gap, the robot holds
