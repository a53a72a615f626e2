# Grasp quality, graspability maps and grade look-up (garrt::planning).
