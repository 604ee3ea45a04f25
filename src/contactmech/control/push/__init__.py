"""Model-predictive control of the pusher-slider (Hogan and Rodriguez, WAFR 2016).

The family-of-modes MPC (:mod:`.mpc`) and the mixed-integer MPC (:mod:`.miqp`) on the
pusher-slider model of :mod:`contactmech.pushing.pusher_slider`, the references they track
(:mod:`.reference`), the closed loop with the push simulator as the plant and the table of
controllers it picks from (:mod:`.loop`), and the task a push-MPC file describes (:mod:`.task`).
The pushing pipeline is :mod:`contactmech.pushing` (mechanics), :mod:`contactmech.planning.push`
(plans) and this package (tracking them).
"""
