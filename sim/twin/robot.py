"""The robot in the twin: differential drive, wheel odometry and the manipulator."""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
import pybullet
from pybullet_utils.bullet_client import BulletClient

from trolleybot.frames import Pose2, wrap_angle, yaw_from_rotation
from trolleybot.settings import RobotConfig
from trolleybot.sim.twin.bullet import base_frame, joint_indices, link_frame
from trolleybot.sim.twin.urdf import FINGER_THICKNESS_M


@dataclass(frozen=True)
class JointTargets:
    """Manipulator position targets: carriage height (m), arm extension (m), finger gap (m)."""

    lift_m: float
    reach_m: float
    gripper_m: float


@dataclass(frozen=True)
class JointStates:
    """Measured manipulator joint positions (m), same meaning as :class:`JointTargets`."""

    lift_m: float
    reach_m: float
    gripper_m: float


def wheel_speeds(v: float, omega: float, track: float, radius: float) -> tuple[float, float]:
    """Left and right wheel angular velocities (rad/s) for body twist ``v`` (m/s), ``omega`` (rad/s)."""
    return (v - omega * track / 2) / radius, (v + omega * track / 2) / radius


def _slew(current: float, target: float, max_step: float) -> float:
    return current + max(-max_step, min(max_step, target - current))


class SimRobot:
    """Drives the robot body from twist commands and integrates wheel odometry.

    The twist command is rate limited to the configured accelerations, turned into wheel
    velocities and applied with the wheels' torque limit; odometry integrates the measured
    wheel rotation with a random-walk travel error per wheel.
    """

    def __init__(self, client: BulletClient, body: int, cfg: RobotConfig, rng: np.random.Generator):
        self.client = client
        self.body = body
        self.cfg = cfg
        self.rng = rng
        joints = joint_indices(client, body)
        self.left, self.right = joints["left_wheel_joint"], joints["right_wheel_joint"]
        self.lift, self.reach = joints["lift_joint"], joints["reach_joint"]
        self.fingers = (joints["finger_upper_joint"], joints["finger_lower_joint"])
        self.camera_link = joints["camera_joint"]
        self.grasp_link = joints["grasp_point_joint"]
        # commanded twist after rate limiting
        self.v = 0.0
        self.omega = 0.0
        self.targets = JointTargets(cfg.manipulator.lift_range_m[0], cfg.manipulator.reach_range_m[0], cfg.manipulator.gripper_open_m)
        # the gyro's own generator: its offset and scale for the run, then its noise
        g = cfg.gyro
        self._gyro_rng = np.random.default_rng(rng.integers(2**63))
        self.gyro_bias = float(self._gyro_rng.uniform(-g.bias_rad_s, g.bias_rad_s))
        self.gyro_scale = 1.0 + float(self._gyro_rng.uniform(-g.scale_error, g.scale_error))
        self.gyro_z = 0.0
        self._setup_dynamics()
        self.reset_odometry()
        for j in (self.lift, self.reach, *self.fingers):
            client.resetJointState(body, j, 0.0)
        client.resetJointState(body, self.lift, self.targets.lift_m)
        client.resetJointState(body, self.reach, self.targets.reach_m)
        for f in self.fingers:
            client.resetJointState(body, f, self.targets.gripper_m / 2)
        self.apply_joint_targets(self.targets)

    def _setup_dynamics(self) -> None:
        c, b, w = self.client, self.body, self.cfg.wheels
        for j in (self.left, self.right):
            c.changeDynamics(b, j, lateralFriction=w.friction, rollingFriction=0.0, spinningFriction=0.0)
        joints = joint_indices(c, b)
        for name in ("front_caster_joint", "rear_caster_joint"):
            c.changeDynamics(b, joints[name], lateralFriction=0.0, rollingFriction=0.0, spinningFriction=0.0)

    @property
    def manipulator_links(self) -> tuple[int, ...]:
        """Link indices of the lift carriage, the reach arm and the two fingers."""
        return (self.lift, self.reach, *self.fingers)

    def pass_through(self, body: int, link: int) -> None:
        """Let the fingers pass through ``link`` of ``body`` (a trolley's grasp bar, which they
        close around); every other part of the manipulator stays solid to it."""
        for f in self.fingers:
            self.client.setCollisionFilterPair(self.body, body, f, link, enableCollision=0)

    def reset_odometry(self) -> None:
        """Start odometry afresh: odom is base_link now."""
        self.odom = Pose2(0.0, 0.0, 0.0)
        self.odom_twist = (0.0, 0.0)
        self._wheel_angles = self._read_wheel_angles()
        self._true_yaw = self.pose().yaw
        self.wheel_scale = np.ones(2)  # measured / true travel per wheel (a radius error: a fault)

    def _read_wheel_angles(self) -> np.ndarray:
        return np.array([self.client.getJointState(self.body, j)[0] for j in (self.left, self.right)])

    def apply_twist(self, v_cmd: float, omega_cmd: float, dt: float) -> None:
        """Rate-limit the command by one physics step ``dt`` (s) and set the wheel motors."""
        lim = self.cfg.limits
        v_cmd = max(-lim.v_max_m_s, min(lim.v_max_m_s, v_cmd))
        omega_cmd = max(-lim.omega_max_rad_s, min(lim.omega_max_rad_s, omega_cmd))
        self.v = _slew(self.v, v_cmd, lim.accel_max_m_s2 * dt)
        self.omega = _slew(self.omega, omega_cmd, lim.alpha_max_rad_s2 * dt)
        wl, wr = wheel_speeds(self.v, self.omega, self.cfg.wheels.track_m, self.cfg.wheels.radius_m)
        self.client.setJointMotorControlArray(
            self.body,
            [self.left, self.right],
            pybullet.VELOCITY_CONTROL,
            targetVelocities=[wl, wr],
            forces=[self.cfg.wheels.max_torque_nm] * 2,
        )

    def stop(self) -> None:
        """Drop the commanded twist to zero at once (an emergency stop, not rate limited)."""
        self.v = self.omega = 0.0
        self.client.setJointMotorControlArray(self.body, [self.left, self.right], pybullet.VELOCITY_CONTROL, targetVelocities=[0.0, 0.0], forces=[self.cfg.wheels.max_torque_nm] * 2)

    def apply_joint_targets(self, targets: JointTargets) -> None:
        """Position-control the manipulator joints toward ``targets`` (clipped to their ranges)."""
        m = self.cfg.manipulator
        lift = float(np.clip(targets.lift_m, *m.lift_range_m))
        reach = float(np.clip(targets.reach_m, *m.reach_range_m))
        grip = float(np.clip(targets.gripper_m, 0.0, m.gripper_open_m))
        self.targets = JointTargets(lift, reach, grip)
        c, b = self.client, self.body
        c.setJointMotorControl2(b, self.lift, pybullet.POSITION_CONTROL, targetPosition=lift, maxVelocity=m.lift_speed_m_s, force=800.0)
        c.setJointMotorControl2(b, self.reach, pybullet.POSITION_CONTROL, targetPosition=reach, maxVelocity=m.reach_speed_m_s, force=400.0)
        for f in self.fingers:
            c.setJointMotorControl2(b, f, pybullet.POSITION_CONTROL, targetPosition=grip / 2, maxVelocity=m.gripper_speed_m_s / 2, force=100.0)

    def jaw_beam_broken(self) -> bool:
        """Whether something other than the robot breaks the light beam across the jaws' tips.

        The beam runs from the upper finger to the lower one, just inside their tips (a throat
        sensor, as grippers that take a bar blind carry): reaching forward with the jaws open,
        it breaks when the tips reach the near side of the bar, whatever the camera's estimate
        of the bar said. With the jaws closed there is no gap and nothing to see.
        """
        tip = self.cfg.manipulator.finger_length_m - self.cfg.manipulator.jaw_beam_inset_m
        upper, lower = (link_frame(self.client, self.body, f) for f in self.fingers)
        # from just outside each finger's inner face (a ray starting inside a shape may miss it)
        start = upper @ np.array([tip, 0.0, -FINGER_THICKNESS_M / 2 - 0.001, 1.0])
        end = lower @ np.array([tip, 0.0, FINGER_THICKNESS_M / 2 + 0.001, 1.0])
        if start[2] - end[2] < 0.002:
            return False
        hit = self.client.rayTest(start[:3].tolist(), end[:3].tolist())[0]
        return hit[0] >= 0 and hit[0] != self.body

    def joint_states(self) -> JointStates:
        c, b = self.client, self.body
        finger = sum(c.getJointState(b, f)[0] for f in self.fingers)
        return JointStates(c.getJointState(b, self.lift)[0], c.getJointState(b, self.reach)[0], finger)

    def update_odometry(self, dt: float) -> None:
        """Integrate encoder travel since the last call (called once per control step of ``dt`` s)."""
        angles = self._read_wheel_angles()
        travel = (angles - self._wheel_angles) * self.cfg.wheels.radius_m * self.wheel_scale
        self._wheel_angles = angles
        sigma = self.cfg.odometry.wheel_sigma_m_per_sqrt_m
        if sigma > 0:
            travel = travel + self.rng.normal(0.0, 1.0, 2) * sigma * np.sqrt(np.abs(travel))
        d_left, d_right = float(travel[0]), float(travel[1])
        ds = (d_left + d_right) / 2
        dyaw = (d_right - d_left) / self.cfg.wheels.track_m
        mid = self.odom.yaw + dyaw / 2
        self.odom = Pose2(self.odom.x + ds * math.cos(mid), self.odom.y + ds * math.sin(mid), float(wrap_angle(self.odom.yaw + dyaw)))
        self.odom_twist = (ds / dt, dyaw / dt)
        self._update_gyro(dt)

    def _update_gyro(self, dt: float) -> None:
        """The gyro's yaw rate (rad/s) averaged over the last control step: the body's true turn,
        scaled, plus the wandering offset and white noise of the sensor's density."""
        g = self.cfg.gyro
        yaw = self.pose().yaw
        rate = float(wrap_angle(yaw - self._true_yaw)) / dt
        self._true_yaw = yaw
        self.gyro_bias += g.bias_walk_rad_s_per_sqrt_s * math.sqrt(dt) * float(self._gyro_rng.normal())
        self.gyro_z = self.gyro_scale * rate + self.gyro_bias + g.noise_rad_s_per_sqrt_hz / math.sqrt(dt) * float(self._gyro_rng.normal())

    def pose(self) -> Pose2:
        """Ground-truth base_link pose in world (for labels, metrics and tests only)."""
        frame = base_frame(self.client, self.body)
        return Pose2(float(frame[0, 3]), float(frame[1, 3]), yaw_from_rotation(frame[:3, :3]))

    def camera_link_frame(self) -> np.ndarray:
        """``(4, 4)`` camera_link pose in world."""
        return link_frame(self.client, self.body, self.camera_link)

    def grasp_point(self) -> np.ndarray:
        """``(3,)`` world position of the point between the fingertips."""
        return link_frame(self.client, self.body, self.grasp_link)[:3, 3]
