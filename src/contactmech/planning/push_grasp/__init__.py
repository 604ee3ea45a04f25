"""Push–grasp task planning: the gripper and a direct grasp's capture region
(:mod:`.gripper`), the batched replays under pose uncertainty (:mod:`.capture`), the
Stewart–Trinkle replay of the jaws closing (:mod:`.replay`) and the planner (:mod:`.plan`)."""
