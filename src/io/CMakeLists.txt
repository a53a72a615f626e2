# garrt::io — CSV, the pose CSV, atomic output files, SHA-256.
garrt_module(io SOURCES atomic_file.cpp csv.cpp pose_csv.cpp sha256.cpp DEPS garrt::geometry)
