"""Tasks of the LQP controller: what the robot should do (§2.3.1, §2.3.4, §2.3.6).

Acceleration tasks (joint, frame, CoM; Eqs. 2.27-2.28) and wrench tasks (torque,
contact force; Eqs. 2.29-2.30), each ‖K_N K_H (E X − f)‖² with a weight ω, a level
and an activity flag; their servo laws (PD with an SE(3) error, trajectory tracking
with feed-forward, force PI) and weight schedules (Eq. 2.50).
"""

from wbc.tasks.acceleration_task import AccelerationTask
from wbc.tasks.com_task import COM_COMPONENTS, CoMTask
from wbc.tasks.contact_force_task import ContactForceTask
from wbc.tasks.frame_task import COMPONENTS, ORIENTATION, POSITION, FrameTask
from wbc.tasks.homogenization import HOMOGENIZATIONS, NORMALIZATIONS, task_scaling
from wbc.tasks.joint_task import JointTask
from wbc.tasks.layout import DecisionLayout
from wbc.tasks.servo import ForcePIServo, PDServo
from wbc.tasks.swing_trajectory import FootPath, SwingFootTrajectory
from wbc.tasks.task import Task
from wbc.tasks.torque_task import TorqueTask
from wbc.tasks.trajectory import (
    MinimumJerkPose,
    MinimumJerkTrajectory,
    SampledTrajectory,
    Setpoint,
    Trajectory,
    TrajectoryPoint,
)
from wbc.tasks.walking import ContactEvent, ContactSwitch, Walking
from wbc.tasks.walking_pattern import (
    Footstep,
    FootstepZMPReference,
    StepParameters,
    SupportPhase,
    WalkingPattern,
)
from wbc.tasks.weight_schedule import WeightSchedule
from wbc.tasks.wrench_task import WrenchTask
from wbc.tasks.zmp_preview import (
    ConstantZMP,
    PreviewPrediction,
    SinusoidalZMP,
    ZMPPreviewController,
    ZMPPreviewTask,
    ZMPReference,
)

__all__ = [
    "COMPONENTS",
    "COM_COMPONENTS",
    "HOMOGENIZATIONS",
    "NORMALIZATIONS",
    "ORIENTATION",
    "POSITION",
    "AccelerationTask",
    "CoMTask",
    "ConstantZMP",
    "ContactEvent",
    "ContactForceTask",
    "ContactSwitch",
    "DecisionLayout",
    "FootPath",
    "Footstep",
    "FootstepZMPReference",
    "ForcePIServo",
    "FrameTask",
    "JointTask",
    "MinimumJerkPose",
    "MinimumJerkTrajectory",
    "PDServo",
    "PreviewPrediction",
    "SampledTrajectory",
    "Setpoint",
    "SinusoidalZMP",
    "StepParameters",
    "SupportPhase",
    "SwingFootTrajectory",
    "Task",
    "TorqueTask",
    "Trajectory",
    "TrajectoryPoint",
    "Walking",
    "WalkingPattern",
    "WeightSchedule",
    "WrenchTask",
    "ZMPPreviewController",
    "ZMPPreviewTask",
    "ZMPReference",
    "task_scaling",
]
