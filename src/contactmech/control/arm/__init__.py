"""Controllers of the simulator's planar robot arms, and the registry that builds them from
scene files (:mod:`.base`).

Each module implements the interface the step calls
(:class:`~contactmech.dynamics.controller.Controller`: a measured
:class:`~contactmech.dynamics.controller.RobotState` in, joint torques out) and registers its
scene-file ``type`` with :func:`~contactmech.control.arm.base.register_controller`: a new
controller is one module here, imported by :mod:`contactmech.control`, and its row in
docs/file-formats.md.
"""
