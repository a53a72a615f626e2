# garrt::density — Gaussian x vMF mixtures, truncated sampling, the density JSON, EM for GMMs. The
# draws (templated on the engine) are header-only; the rest is compiled here.
garrt_module(density
  SOURCES density_json.cpp gaussian_mixture_em.cpp mixture.cpp sampling.cpp
  DEPS garrt::stats garrt::geometry garrt::io nlohmann_json::nlohmann_json)
