# garrt::stats — special functions, distributions and samplers; header-only (templates on the URBG).
garrt_module(stats DEPS garrt::base Eigen3::Eigen Boost::headers)
