# garrt::io — CSV, the pose CSV, atomic output files, SHA-256, UTF-8 checks.
garrt_module(io SOURCES atomic_file.cpp csv.cpp pose_csv.cpp sha256.cpp utf8.cpp DEPS garrt::geometry)
