# garrt::density — Gaussian x vMF mixtures, truncated sampling, the density JSON, EM for GMMs.
garrt_module(density DEPS garrt::stats garrt::geometry garrt::io nlohmann_json::nlohmann_json)
