"""Pure controllers of guidesim: the paper's dual loop and the baselines.

Inner loop (joint space): :class:`ModifiedSMC` (eqs. 3-7) and the baselines
:class:`PDGravity`, :class:`ComputedTorque`, :class:`FirstOrderSMC`.
Outer loop (task space): :class:`OuterLoop` (mode select 14, adaptive admittance 15/17/18),
:class:`JointReference` (eq. 16), :class:`ConstraintMonitor`, :class:`ForceConditioner`.
:class:`DualLoopController` wires them as Figure 2 of the paper. Nothing here touches MuJoCo,
threads or a GUI: parameters and measured state in, torque or reference out.
"""

from controllers.admittance import AdaptiveAdmittance
from controllers.baselines import ComputedTorque, FirstOrderSMC, PDGravity
from controllers.conditioning import Biquad, ForceConditioner
from controllers.constraints import ConstraintMonitor, smoothstep
from controllers.dual_loop import INNER_LOOPS, DualLoopController, make_inner_loop
from controllers.encoder import VelocityEstimator
from controllers.errors import ControllerConfigError, ControllerError, ModelError
from controllers.inner_loop import InnerLoop, JointTarget
from controllers.nominal_model import NominalModel
from controllers.outer_loop import Mode, OuterLoop
from controllers.params import (
    AdmittanceParams,
    ConditioningParams,
    ConstraintParams,
    ControllerParams,
    FOSMCParams,
    PDParams,
    ReferenceParams,
    SMCParams,
)
from controllers.reference import JointReference
from controllers.smc import ModifiedSMC

__all__ = [
    "INNER_LOOPS",
    "AdaptiveAdmittance",
    "AdmittanceParams",
    "Biquad",
    "ComputedTorque",
    "ConditioningParams",
    "ConstraintMonitor",
    "ConstraintParams",
    "ControllerConfigError",
    "ControllerError",
    "ControllerParams",
    "DualLoopController",
    "FOSMCParams",
    "FirstOrderSMC",
    "ForceConditioner",
    "InnerLoop",
    "JointReference",
    "JointTarget",
    "Mode",
    "ModelError",
    "ModifiedSMC",
    "NominalModel",
    "OuterLoop",
    "PDGravity",
    "PDParams",
    "ReferenceParams",
    "SMCParams",
    "VelocityEstimator",
    "make_inner_loop",
    "smoothstep",
]
