# GA-RRT planner, goal regions, metrics and experiments (garrt::planning).
