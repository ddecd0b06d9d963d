# The perturbation tests build real Simulations of the shipped models (dynamics).
sinew_test(render_tests sinew_render sinew_dynamics nlohmann_json::nlohmann_json)
