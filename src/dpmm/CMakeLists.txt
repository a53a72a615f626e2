# garrt::dpmm — the Dirichlet-process Gaussian x vMF mixture and its Gibbs sampler. The draws
# (templated on the engine) are header-only; the rest is compiled here.
garrt_module(dpmm
  SOURCES chain.cpp data.cpp diagnostics.cpp fit.cpp fit_io.cpp gibbs.cpp options.cpp priors.cpp proposal.cpp singletons.cpp split_merge.cpp state.cpp summary.cpp
  DEPS garrt::density Threads::Threads)
