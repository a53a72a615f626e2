# garrt::geometry — quaternions and poses; header-only.
garrt_module(geometry DEPS garrt::base Eigen3::Eigen)
