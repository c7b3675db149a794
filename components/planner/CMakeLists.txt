# The planner: filled in by the NAV work.
