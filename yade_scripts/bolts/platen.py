"""A bolt's own axes, and a rigid platen driven along them: what a scene needs to lay a bolt
in any direction and load a block along it.

Bolt frame
    ``BoltFrame(angle_deg, pivot_m)``: the bolt axis e_s = (cos a, sin a) and its normal
    e_n = (-sin a, cos a) (e_s turned +90 deg), a counter-clockwise from the global x axis,
    and the rigid rotation about the pivot that carries the scene's local coordinates
    (s along the bolt, n across it) to global ones. At multiples of 90 deg the cosine and
    sine are exact (0, +-1), so angle 0 is the identity bit for bit. A scene built in local
    coordinates and mapped with ``to_global`` is the same scene at every angle, rotated;
    what it measures is projected back with ``along`` / ``across``.

Platen drive
    YADE's clumps and ``State.blockedDOFs`` act per global axis, and so does NewtonIntegrator's
    local damping (each global component of a body's acceleration is damped alone). A platen
    that must move along an inclined bolt at a prescribed speed, free and force-loaded normal
    to it, cannot be built from blockedDOFs in x and y. ``PlatenDrive`` therefore blocks
    every degree of freedom of the platen's clump (so NewtonIntegrator only moves it,
    ``pos += vel dt``, members following rigidly, and it can never rotate) and sets its
    velocity itself, once per step, from an engine placed just before NewtonIntegrator
    (after every contact law and the PIM engine have added their forces):

    * along e_s: the prescribed velocity v(t) (a raised-cosine ramp, then constant;
      ``ramp_velocity``); the force the
      loading system applies to do so is, by Newton's law on the platen,
      F_s = m (v_new - v_old) / dt - f_s, with f_s the e_s component of the force of the
      block on the platen (the sum over the clump's members, plus any force on the clump
      body itself; after NewtonIntegrator the same sum is O.forces.f(clump, sync=True));
    * along e_n: free, under the applied force -N e_n (N > 0 pushes it towards -e_n,
      e.g. onto a bolt below it): a_n = (f_n - N) / m, damped as NewtonIntegrator damps a free body
      (a_n *= 1 - d sign(a_n (v_n + a_n dt / 2)), d the scene's damping) but in the
      bolt's axes, then v_n += a_n dt (the same leapfrog step as NewtonIntegrator's).

    Both the applied normal force and the loading system's axial force are thus known
    exactly: they are what the drive applies, not what the interface law books.
    Per-step values are accumulated, and ``take_means`` returns their means since the
    last call (forces, and the platen's displacement relative to the bolt, over the same
    steps): a record every n steps is then a mean over those n steps, not one sample of a
    force that vibrates from step to step.
"""
from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from ..common.runners import python_runner


def _cos_sin(angle_deg: float) -> tuple[float, float]:
    """cos and sin of angle_deg (deg), exact at multiples of 90 deg."""
    quarter, rest = divmod(float(angle_deg), 90.0)
    if rest == 0.0:
        return ((1.0, 0.0), (0.0, 1.0), (-1.0, 0.0), (0.0, -1.0))[int(quarter) % 4]
    a = math.radians(angle_deg)
    return math.cos(a), math.sin(a)


@dataclass(frozen=True)
class BoltFrame:
    """The axes of a straight bolt: e_s along it at angle_deg (deg, counter-clockwise from
    global x), e_n across it, origin pivot_m (m) on the axis."""

    angle_deg: float = 0.0
    pivot_m: tuple = (0.0, 0.0)

    @property
    def axis(self) -> np.ndarray:
        c, s = _cos_sin(self.angle_deg)
        return np.array([c, s])

    @property
    def normal(self) -> np.ndarray:
        c, s = _cos_sin(self.angle_deg)
        return np.array([-s, c])

    def to_global(self, local_m) -> np.ndarray:
        """Global x, y (m) of local (s, n) points (m), shape (2,) or (N, 2)."""
        p = np.asarray(local_m, dtype=float)
        s, n = p[..., 0:1], p[..., 1:2]
        out = np.asarray(self.pivot_m, float) + s * self.axis + n * self.normal
        return out.reshape(p.shape)

    def to_local(self, global_m) -> np.ndarray:
        """Local (s, n) (m) of global x, y points (m), shape (2,) or (N, 2)."""
        p = np.asarray(global_m, dtype=float)[..., :2] - np.asarray(self.pivot_m, float)
        return np.stack([p @ self.axis, p @ self.normal], axis=-1)

    def along(self, vector) -> np.ndarray:
        """Component(s) along the bolt of global vector(s) (x, y[, z])."""
        return np.asarray(vector, dtype=float)[..., :2] @ self.axis

    def across(self, vector) -> np.ndarray:
        """Component(s) along the bolt normal e_n of global vector(s) (x, y[, z])."""
        return np.asarray(vector, dtype=float)[..., :2] @ self.normal


class PlatenDrive:
    """Drives the clump clump_id along frame's axis and loads it along -e_n (module
    docstring). reference_ids: bodies the platen's displacement is measured relative to
    (the bolt's balls; their mean displacement along e_s and e_n is subtracted).
    damping: the local damping (-) applied to the platen's free (normal) motion."""

    def __init__(self, clump_id: int, frame: BoltFrame, damping: float,
                 reference_ids=(), label: str = "platen"):
        from yade import O
        self.id = int(clump_id)
        self.frame = frame
        self.damping = float(damping)
        self.label = label
        body = O.bodies[self.id]
        if not body.isClump:
            raise ValueError(f"body {self.id} is not a clump: PlatenDrive drives a clump")
        self.state = body.state
        self.members = sorted(int(i) for i in body.shape.members.keys())
        self.state.blockedDOFs = "xyzXYZ"
        self.state.vel = (0.0, 0.0, 0.0)
        self.state.angVel = (0.0, 0.0, 0.0)
        self.mass = float(self.state.mass)
        self.reference_ids = [int(i) for i in reference_ids]
        self._platen0 = (float(self.state.pos[0]), float(self.state.pos[1]))
        self._axes = (tuple(float(x) for x in frame.axis), tuple(float(x) for x in frame.normal))
        self._reference0 = self._reference_position()
        self._ramp = (0.0, 0.0, O.iter, 1)        # velocity from, to (m/s), first iter, steps
        self._normal_ramp = (0.0, 0.0, O.iter, 1)  # normal force from, to (N), first, steps
        self.axial_force_N = 0.0    # last step: the loading system's force along e_s
        self.normal_force_N = 0.0   # last step: the applied normal force (along -e_n)
        self.block_force_N = (0.0, 0.0)  # last step: the block's force on the platen (s, n)
        self._sums = [0.0] * 5
        self._count = 0

    # ---- the loading programme ------------------------------------------------------
    def engine(self):
        """The PyRunner to place just before NewtonIntegrator (run at every step, the
        scene's first included: a PyRunner skips it unless initRun)."""
        runner = python_runner(self.step, 1, f"{self.label}_drive")
        runner.initRun = True
        return runner

    def ramp_velocity(self, v_from: float, v_to: float, steps: int):
        """Axial velocity (m/s) from v_from to v_to over `steps` steps, then held. The ramp
        is a raised cosine, v_from + (v_to - v_from) (1 - cos(pi f)) / 2 at fraction f of
        it: the acceleration rises from and falls back to zero, so the ramp's end does not
        set the block's vibration modes (periods well below the ramp's) ringing, as the
        step in acceleration of a linear ramp does."""
        from yade import O
        self._ramp = (float(v_from), float(v_to), O.iter, max(1, int(steps)))

    def ramp_normal_force(self, n_from: float, n_to: float, steps: int):
        """Applied normal force (N, > 0 towards the bolt) linearly over `steps` steps."""
        from yade import O
        self._normal_ramp = (float(n_from), float(n_to), O.iter, max(1, int(steps)))

    def ramps_done(self) -> bool:
        from yade import O
        return all(O.iter >= first + steps for _, _, first, steps in (self._ramp,
                                                                      self._normal_ramp))

    @staticmethod
    def _at(ramp, iteration, smooth=False):
        v0, v1, first, steps = ramp
        f = min(1.0, max(0.0, (iteration - first) / steps))
        if smooth:
            f = 0.5 * (1.0 - math.cos(math.pi * f))
        return v0 + (v1 - v0) * f

    # ---- one step (before NewtonIntegrator) -------------------------------------------
    def step(self):
        # Plain floats: this runs every step (numpy's small-array overheads would dominate).
        from yade import O
        forces = O.forces
        f = forces.f(self.id, sync=True)
        fx, fy = f[0], f[1]
        for i in self.members:
            f = forces.f(i)
            fx += f[0]
            fy += f[1]
        (cs, sn), (nx, ny) = self._axes
        fs, fn = fx * cs + fy * sn, fx * nx + fy * ny
        v = self.state.vel
        vs_old, vn = v[0] * cs + v[1] * sn, v[0] * nx + v[1] * ny
        dt = O.dt
        vs = self._at(self._ramp, O.iter + 1, smooth=True)
        normal = self._at(self._normal_ramp, O.iter + 1)
        a_n = (fn - normal) / self.mass
        g = a_n * (vn + 0.5 * dt * a_n)
        if self.damping and g != 0.0:
            a_n *= 1.0 - self.damping * math.copysign(1.0, g)
        vn += a_n * dt
        vx, vy = vs * cs + vn * nx, vs * sn + vn * ny
        self.state.vel = (vx, vy, 0.0)
        self.axial_force_N = self.mass * (vs - vs_old) / dt - fs
        self.normal_force_N = normal
        self.block_force_N = (fs, fn)
        # Where this step leaves the platen (NewtonIntegrator moves it by vel dt next).
        p = self.state.pos
        mx, my = p[0] + vx * dt - self._platen0[0], p[1] + vy * dt - self._platen0[1]
        sums = self._sums
        sums[0] += self.axial_force_N
        sums[1] += normal
        sums[2] += mx * cs + my * sn
        sums[3] += mx * nx + my * ny
        sums[4] += fs
        self._count += 1

    # ---- what is measured ------------------------------------------------------------
    def _reference_position(self) -> np.ndarray:
        from yade import O
        if not self.reference_ids:
            return np.zeros(2)
        return np.mean([np.array(O.bodies[i].state.pos)[:2] for i in self.reference_ids], axis=0)

    def _reference_displacement(self) -> np.ndarray:
        """(along e_s, along e_n) displacement (m) of the reference bodies, now."""
        d = self._reference_position() - self._reference0
        return np.array([self.frame.along(d), self.frame.across(d)])

    def displacement_m(self) -> np.ndarray:
        """Platen displacement (m) relative to the reference bodies, (along e_s, along e_n),
        since the drive was made."""
        d = np.array(self.state.pos)[:2] - np.array(self._platen0)
        return np.array([self.frame.along(d), self.frame.across(d)]) \
            - self._reference_displacement()

    def take_means(self) -> dict:
        """Means over the steps since the last call of: the loading system's axial force
        (N), the applied normal force (N), the platen's displacement (m) along e_s and e_n
        relative to the reference bodies (the platen's own displacement is averaged over the
        same steps as the forces; the reference's, usually a fixed bolt, is read now), and
        the block's axial force on the platen (N)."""
        if self._count == 0:
            d = self.displacement_m()
            values = (self.axial_force_N, self.normal_force_N, d[0], d[1],
                      float(self.block_force_N[0]))
        else:
            values = np.array(self._sums) / self._count
            # The reference (a bolt, usually fixed) is read now, not averaged.
            values[2:4] -= self._reference_displacement()
        self._sums = [0.0] * 5
        self._count = 0
        return dict(zip(("axial_force_N", "normal_force_N", "axial_disp_m", "normal_disp_m",
                         "block_axial_force_N"), (float(x) for x in values)))
