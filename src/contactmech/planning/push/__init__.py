"""Push planning: sticking pushes that take a slider from a start to a goal pose.

The planner (:mod:`.plan`), its motion primitives (:mod:`.primitives`, one per face and
curvature), the search over them (:mod:`.search`) and the exact connections that close a plan
(:mod:`.connect`). The mechanics are :mod:`contactmech.pushing`'s; tracking a plan in closed
loop is :mod:`contactmech.control.push`.
"""
