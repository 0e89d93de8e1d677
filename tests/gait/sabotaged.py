"""A step planner made to plan one bad step on purpose (for the closed-loop tests).

It is quadnav's A* subclassed, as a plugin would be: ``plan`` moves the landing of the
middle step 0.45 m further along the heading, out of the limb's reach (the gait cannot
walk it cleanly), and the foot stays there until it moves again. ``replan``, the closed
loop's, is the A*'s own, untouched.
"""

from __future__ import annotations

import dataclasses

import numpy as np

from quadnav.planning.steps.astar import AStarStepPlanner

OVERSHOOT = 0.8  # metres past the planned landing: beyond what any torso pose lets the limb reach


class SabotagedPlanner(AStarStepPlanner):
    def plan(self, maps, body_path, robot, reach, start, goal):
        plan = super().plan(maps, body_path, robot, reach, start, goal)
        k = plan.n_steps // 2
        leg = int(plan.legs[k])
        heading = np.array([np.cos(start[2]), np.sin(start[2])])
        target = plan.stances[k, leg - 1, :2] + OVERSHOOT * heading
        _, bad = maps.scatter.nearest(target[None])
        bad = int(np.asarray(bad).ravel()[0])
        stances, indices = plan.stances.copy(), plan.indices.copy()
        j = k
        while j < plan.n_steps and (j == k or plan.legs[j] != leg):
            stances[j, leg - 1] = maps.scatter.xyz[bad]
            indices[j + 1, leg - 1] = bad
            j += 1
        self.sabotaged = (k, leg, bad)
        return dataclasses.replace(plan, stances=stances, indices=indices)
