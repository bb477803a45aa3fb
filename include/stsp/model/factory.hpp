#pragma once
#include <memory>
#include <string>
#include <vector>

#include "stsp/model/model.hpp"
#include "stsp/model/stsp_network.hpp"

namespace stsp {

// Names accepted by --model: "stsp", "stuart-landau", "van-der-pol", "lorenz", "bautin",
// "bogdanov-takens".
std::vector<std::string> model_names();
// The STSP network takes `p`; reference systems start from their defaults.
// Throws InputError for an unknown name.
std::unique_ptr<Model> make_model(const std::string& name, const StspParameters& p = {});

}  // namespace stsp
