"""OMPL path planning in SE(2) for a footprint in the world's distance field.

``Planner.plan(start, goal, footprint)`` returns a collision-free path of poses, simplified and
interpolated for the controller, or raises a typed ``PlanningError``:

- ``StartOccupied`` / ``GoalOccupied``: the footprint collides at the start / goal;
- ``NoPathFound``: start and goal are not connected even for a disc the size of the footprint's
  narrowest part (a flood fill of the distance field proves it, fast);
- ``PlannerTimedOut``: OMPL found no path within the time limit.

State spaces (SE(2), Reeds-Shepp or Dubins curves) and planner are config choices; ``bench plan``
measures them. A differential-drive robot can follow Reeds-Shepp curves (forward, reverse, turning
radius) and Dubins curves (forward only) exactly; plain SE(2) paths need in-place turns at their
vertices. Each request plans in every configured space and keeps the cheapest path.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass

import cv2
import numpy as np

from trolleybot.frames import Pose2, wrap_angle
from trolleybot.planning.footprint import Footprint
from trolleybot.planning.world import WorldMap
from trolleybot.settings import PlanningConfig


class PlanningError(RuntimeError):
    """A plan could not be made; the subclass says why."""


class InvalidPose(PlanningError):
    """A start or goal that is no pose (NaN or infinite), from a malformed request."""


class StartOccupied(PlanningError):
    pass


class GoalOccupied(PlanningError):
    """The goal, or a pose of the straight finish into it, is taken; ``at`` (map) is that pose."""

    def __init__(self, message: str, at: Pose2 | None = None):
        super().__init__(message)
        self.at = at


class NoPathFound(PlanningError):
    pass


class PlannerTimedOut(PlanningError):
    pass


@dataclass(frozen=True)
class Path:
    """A planned path in the map.

    Attributes
    ----------
    poses : (N, 3) x, y (m), yaw (rad), spaced about ``waypoint_spacing_m``
    length_m : path length in the plane
    planning_time_s : wall time of the request
    footprint : name of the footprint planned for
    """

    poses: np.ndarray
    length_m: float
    planning_time_s: float
    footprint: str


def _so2(yaw: float) -> float:
    """Yaw in [-pi, pi), the interval OMPL's SO(2) accepts."""
    return (yaw + math.pi) % (2 * math.pi) - math.pi


def _quiet_ompl() -> None:
    from ompl import util as ou

    ou.setLogLevel(ou.LogLevel.LOG_WARN)


def _length(poses: np.ndarray) -> float:
    """Length (m) of the polyline through ``poses (N, 3)`` in the plane."""
    return float(np.sum(np.hypot(*np.diff(poses[:, :2], axis=0).T)))


def along_heading(poses: np.ndarray) -> np.ndarray:
    """Signed length (m) of each step of ``poses (N, 3)`` along the heading it starts from:
    ``(N-1,)``, negative where the robot reverses."""
    d = np.diff(poses[:, :2], axis=0)
    return np.einsum("ij,ij->i", d, np.column_stack((np.cos(poses[:-1, 2]), np.sin(poses[:-1, 2]))))


def seed_planners(seed: int) -> None:
    """Seed OMPL's random sampling for this process (it takes effect before the first plan only;
    path shortcutting is time-limited, so plans repeat exactly only on an idle machine)."""
    from ompl import util as ou

    global _SEEDED
    if not _SEEDED:  # OMPL refuses (and complains) once its generators exist
        ou.RNG.setSeed(int(seed) % (2**31 - 1) + 1)
        _SEEDED = True


_SEEDED = False


class Planner:
    """Plans for one world and config; footprints are passed per request."""

    def __init__(self, world: WorldMap, cfg: PlanningConfig) -> None:
        _quiet_ompl()
        self.world = world
        self.cfg = cfg

    def is_free(self, pose: Pose2, footprint: Footprint) -> bool:
        """Whether ``footprint`` at ``pose`` (map) clears every obstacle by the margin."""
        d = self.world.clearance(footprint.in_map(pose))
        return bool(np.all(d > self.cfg.clearance_margin_m))

    def plan(self, start: Pose2, goal: Pose2, footprint: Footprint, time_limit_s: float | None = None, straight_finish_m: float = 0.0, turning_radius_m: float | None = None) -> Path:
        """A path from ``start`` to ``goal``; with ``straight_finish_m`` the last stretch is a
        straight drive along the goal's heading (into a corral lane, onto a dock), which a sampling
        planner finds hard in a narrow passage and a straight line solves exactly.
        ``turning_radius_m`` overrides the configured Reeds-Shepp radius (wider turns with a
        trolley in the gripper, whose casters must swivel through every turn)."""
        t0 = time.perf_counter()
        for name, pose in (("start", start), ("goal", goal)):
            if not all(math.isfinite(v) for v in (pose.x, pose.y, pose.yaw)):
                raise InvalidPose(f"the {name} pose ({pose.x}, {pose.y}, {pose.yaw}) is not finite")
        escape = None
        if not self.is_free(start, footprint):
            escape = self._escape(start, footprint)
            if escape is None:
                raise StartOccupied(f"start ({start.x:.2f}, {start.y:.2f}, {math.degrees(start.yaw):.0f} deg) is occupied for the {footprint.name} footprint{self._by(start, footprint)}")
            start = Pose2(*escape[-1])
        if not self.is_free(goal, footprint):
            raise GoalOccupied(f"goal ({goal.x:.2f}, {goal.y:.2f}, {math.degrees(goal.yaw):.0f} deg) is occupied for the {footprint.name} footprint{self._by(goal, footprint)}", goal)
        if straight_finish_m > 0:
            n = max(2, math.ceil(straight_finish_m / self.cfg.waypoint_spacing_m) + 1)
            line = [goal.compose(Pose2(-straight_finish_m * (1 - k / (n - 1)), 0.0, 0.0)) for k in range(n)]
            blocked = [p for p in line if not self.is_free(p, footprint)]
            if blocked:
                raise GoalOccupied(f"the straight {straight_finish_m:.2f} m finish into the goal is blocked for the {footprint.name} footprint at ({blocked[0].x:.2f}, {blocked[0].y:.2f})", blocked[0])
            head = self._plan(start, line[0], footprint, time_limit_s, t0, turning_radius_m)
            tail = np.array([[p.x, p.y, p.yaw] for p in line[1:]])
            path = Path(np.vstack((head.poses, tail)), head.length_m + straight_finish_m, time.perf_counter() - t0, footprint.name)
        else:
            path = self._plan(start, goal, footprint, time_limit_s, t0, turning_radius_m)
        if escape is not None:
            length = float(np.hypot(*(escape[-1, :2] - escape[0, :2])))
            path = Path(np.vstack((escape[:-1], path.poses)), path.length_m + length, time.perf_counter() - t0, footprint.name)
        return path

    def _by(self, pose: Pose2, footprint: Footprint) -> str:
        what, d = self.world.nearest(footprint.in_map(pose))
        return f" ({what}, {d:.2f} m from it; margin {self.cfg.clearance_margin_m:.2f} m)"

    def _escape(self, start: Pose2, footprint: Footprint) -> np.ndarray | None:
        """Poses ``(K, 3)`` of the shortest straight drive, back or forward, from a start inside
        the clearance margin to a pose clear of it, touching nothing on the way; None if there is
        none within ``start_escape_m``."""
        step = self.cfg.waypoint_spacing_m
        n_max = int(self.cfg.start_escape_m / step)
        for n in range(1, n_max + 1):
            for sign in (-1.0, 1.0):
                line = [start.compose(Pose2(sign * step * k, 0.0, 0.0)) for k in range(n + 1)]
                if not self.is_free(line[-1], footprint):
                    continue
                if all(np.all(self.world.clearance(footprint.in_map(p)) > 0.0) for p in line[1:]):
                    return np.array([[p.x, p.y, p.yaw] for p in line])
        return None

    def _plan(self, start: Pose2, goal: Pose2, footprint: Footprint, time_limit_s: float | None, t0: float, turning_radius_m: float | None = None) -> Path:
        """The cheapest of ``solutions_per_space`` paths in each configured state space, in the
        time limit: length plus ``turn_cost_m_per_rad`` per radian turned (turns in place
        included, which a length alone would not count).

        Why several: a sampling planner's first solution, shortcut, keeps the detours of the tree
        it came from. Over the 140 stratified paper_grid approaches (``trolleybot bench plan``,
        2026-12-24), one Reeds-Shepp path each took a median 18.9 s to drive (p90 32.3, max
        46.9 s); the cheapest of two Reeds-Shepp and two Dubins paths 16.0 s (p90 24.0, max
        29.9 s). Dubins curves drive forward only, so
        they need no turn-in-place of a reverse stretch (``_forward``); Reeds-Shepp curves stay for
        the tight places a forward-only path cannot turn in. Shortcutting longer does not help:
        0.05, 0.2 and 0.5 s gave the same paths.
        """
        if not self._connected(start, goal, footprint):
            raise NoPathFound(f"no corridor wide enough for the {footprint.name} footprint joins start and goal")
        radius = self.cfg.turning_radius_m if turning_radius_m is None else turning_radius_m
        limit = time_limit_s if time_limit_s is not None else self.cfg.time_limit_s
        deadline = time.perf_counter() + limit
        margin = self.cfg.clearance_margin_m
        best: tuple[float, np.ndarray] | None = None
        grazed = 0
        for name in self.cfg.state_spaces:
            si, s, g = self._space(name, radius, start, goal, footprint)
            found = 0
            # a solution whose waypoints graze the margin is made again while time is left
            while found < self.cfg.solutions_per_space and time.perf_counter() < deadline:
                poses = self._solve(si, s, g, deadline)
                if poses is None:
                    break  # out of time in this space
                # OMPL checks motions at discrete states (every ~2.5 cm); a waypoint between two of
                # them can graze the margin by a few mm where shortcutting pulled the path tight
                # (about 1 plan in 60 past a pillar with the trolley's footprint). The controller
                # follows the waypoints, so each must clear the margin.
                if not all(self.is_free(Pose2(*p), footprint) for p in poses):
                    grazed += 1
                    continue
                if self.cfg.max_reverse_m is not None and footprint.front_back_symmetric:
                    poses = self._forward(poses, footprint, self.cfg.max_reverse_m)
                found += 1
                cost = self._cost(poses)
                if best is None or cost < best[0]:
                    best = (cost, poses)
        if best is None:
            why = f" whose every waypoint clears the {margin:.2f} m margin ({grazed} grazed it)" if grazed else ""
            raise PlannerTimedOut(f"no path within {limit:.2f} s for the {footprint.name} footprint{why} ({', '.join(self.cfg.state_spaces)})")
        poses = best[1]
        planar = _length(poses)
        return Path(poses, planar, time.perf_counter() - t0, footprint.name)

    def _space(self, name: str, radius: float, start: Pose2, goal: Pose2, footprint: Footprint):
        """OMPL's space information for state space ``name`` over the hall, with the footprint's
        validity checker, and the start and goal states in it."""
        from ompl import base as ob

        space = {"reeds_shepp": lambda: ob.ReedsSheppStateSpace(radius), "dubins": lambda: ob.DubinsStateSpace(radius), "se2": ob.SE2StateSpace}[name]()
        sx, sy = self.world.scene.hall.size_m
        bounds = ob.RealVectorBounds(2)
        bounds.setLow(0, -sx / 2)
        bounds.setHigh(0, sx / 2)
        bounds.setLow(1, -sy / 2)
        bounds.setHigh(1, sy / 2)
        space.setBounds(bounds)
        si = ob.SpaceInformation(space)
        margin = self.cfg.clearance_margin_m
        points = footprint.points

        def valid(state) -> bool:
            p = Pose2(state.getX(), state.getY(), state.getYaw())
            return bool(np.all(self.world.clearance(p.transform_points(points)) > margin))

        si.setStateValidityChecker(valid)
        # check motions every ~2.5 cm of the space's extent
        si.setStateValidityCheckingResolution(0.025 / space.getMaximumExtent())
        si.setup()
        s, g = space.allocState(), space.allocState()
        for st, p in ((s, start), (g, goal)):
            st.setX(p.x)
            st.setY(p.y)
            st.setYaw(_so2(p.yaw))
        return si, s, g

    def _solve(self, si, s, g, deadline: float) -> np.ndarray | None:
        """Poses ``(N, 3)`` of one exact solution, shortcut and interpolated at about the waypoint
        spacing; None if the planner found none by ``deadline`` (perf_counter s)."""
        from ompl import base as ob
        from ompl import geometric as og

        pdef = ob.ProblemDefinition(si)
        pdef.setStartAndGoalStates(s, g, 1e-3)
        planner = {"rrt_connect": og.RRTConnect, "bit_star": og.BITstar, "prm_star": og.PRMstar}[self.cfg.planner](si)
        planner.setProblemDefinition(pdef)
        planner.setup()
        status = planner.solve(max(deadline - time.perf_counter(), 1e-6))
        if status.getStatus() != ob.PlannerStatus.EXACT_SOLUTION:
            return None
        path = pdef.getSolutionPath()
        if self.cfg.simplify_time_s > 0:
            og.PathSimplifier(si).simplify(path, self.cfg.simplify_time_s)
        # the space's path length (Reeds-Shepp, Dubins: along the curves; SE(2): with a yaw term)
        # sets the number of waypoints, so they come out at about the configured spacing or closer
        path.interpolate(max(2, math.ceil(path.length() / self.cfg.waypoint_spacing_m) + 1))
        return np.array([[path.getState(i).getX(), path.getState(i).getY(), path.getState(i).getYaw()] for i in range(path.getStateCount())])

    def _cost(self, poses: np.ndarray) -> float:
        """Length (m) of ``poses (N, 3)`` in the plane plus ``turn_cost_m_per_rad`` per radian of
        yaw change: a proxy for the time to drive it (0.5 m/s against 0.9 rad/s on the approach)."""
        planar = _length(poses)
        return planar + self.cfg.turn_cost_m_per_rad * float(np.sum(np.abs(wrap_angle(np.diff(poses[:, 2])))))

    def _forward(self, poses: np.ndarray, footprint: Footprint, max_reverse_m: float) -> np.ndarray:
        """``poses (N, 3)`` with each reverse stretch longer than ``max_reverse_m`` driven forward:
        the robot turns half a circle in place at its start, drives it facing the way it goes and
        turns back at its end. Same places, same footprint (it is front-back symmetric), but the
        camera sees where the robot goes: Reeds-Shepp paths reverse as readily as they go forward
        (over half of 60 random plans in the default hall reversed more than 1 m), and a person
        who steps in behind a reversing robot is out of its view.

        Where the robot cannot turn round at the stretch's start (something within the margin of
        its swept corners), it reverses to the first pose along the stretch where it can, and
        likewise turns back at the last such pose before the stretch's end. Left in reverse
        whole, such a stretch drove 2.5 m blind out of a tight staging pose into someone
        standing behind the robot, out of view and out of the obstacle memory
        (occlusion/standing_on_line_yaw000 under ideal, on 8dc99f2). A stretch with no such
        pose (a corridor too narrow to turn in) stays in reverse."""
        along = along_heading(poses)
        back = along < 0.0
        out = [poses[:1]]
        i = 0
        while i < len(along):
            j = i
            while j < len(along) and back[j] == back[i]:
                j += 1
            run = poses[i : j + 1]
            if back[i] and _length(run) > max_reverse_m:
                ahead = run.copy()
                ahead[:, 2] = wrap_angle(run[:, 2] + math.pi)
                k, turn_in = next(((k, t) for k in range(len(run)) if (t := self._turn(run[k], math.pi, footprint)) is not None), (None, None))
                m, turn_out = (None, None) if k is None else next(((m, t) for m in range(len(run) - 1, k, -1) if (t := self._turn(ahead[m], math.pi, footprint)) is not None), (None, None))
                if m is not None and _length(run[k : m + 1]) > 0.0:
                    out += [run[1 : k + 1], turn_in[1:], ahead[k + 1 : m + 1], turn_out[1:], run[m + 1 :]]
                    i = j
                    continue
            out.append(run[1:])
            i = j
        return np.vstack(out)

    def _turn(self, pose: np.ndarray, angle: float, footprint: Footprint, step: float = math.radians(5.0)) -> np.ndarray | None:
        """Poses ``(K, 3)`` of a turn in place by ``angle`` (rad, either way round; the first that
        touches nothing) from ``pose (3,)``, every ``step``; None if both ways touch something."""
        n = max(2, math.ceil(abs(angle) / step) + 1)
        for sign in (1.0, -1.0):
            yaws = pose[2] + sign * np.linspace(0.0, abs(angle), n)
            turn = np.column_stack((np.full(n, pose[0]), np.full(n, pose[1]), wrap_angle(yaws)))
            if all(self.is_free(Pose2(*p), footprint) for p in turn[1:]):
                return turn
        return None

    def _connected(self, start: Pose2, goal: Pose2, footprint: Footprint) -> bool:
        """Flood fill of the cells where a disc of the footprint's narrowest half width fits.

        A necessary condition: every pose of a path has its origin at least that far from all
        obstacles, so if no such corridor joins start and goal, no path exists.
        """
        inscribed = footprint.half_width_m + self.cfg.clearance_margin_m
        free = (self.world.distance > inscribed).astype(np.uint8)
        r = self.world.cfg.resolution_m
        cs = np.floor((np.array([start.x, start.y]) - self.world.origin) / r).astype(int)
        cg = np.floor((np.array([goal.x, goal.y]) - self.world.origin) / r).astype(int)
        if not (free[cs[1], cs[0]] and free[cg[1], cg[0]]):
            return True  # too tight a spot for this test to say anything; leave it to the planner
        _n, labels = cv2.connectedComponents(free, connectivity=8)
        return bool(labels[cs[1], cs[0]] == labels[cg[1], cg[0]])
