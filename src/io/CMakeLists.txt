# garrt::io — CSV, the pose CSV, atomic output files, SHA-256.
garrt_module(io DEPS garrt::geometry)
