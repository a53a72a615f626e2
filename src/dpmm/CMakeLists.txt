# garrt::dpmm — the Dirichlet-process Gaussian x vMF mixture and its Gibbs sampler.
garrt_module(dpmm DEPS garrt::density Threads::Threads)
