#include "stsp/model/factory.hpp"

#include <fmt/format.h>

#include "stsp/core/error.hpp"
#include "stsp/model/reference_models.hpp"

namespace stsp {

std::vector<std::string> model_names() { return {"stsp", "stuart-landau", "van-der-pol", "lorenz", "bautin",
                                                "bogdanov-takens"}; }

std::unique_ptr<Model> make_model(const std::string& name, const StspParameters& p) {
  if (name == "stsp") return std::make_unique<IsolatedNetwork>(p);
  if (name == "stuart-landau") return std::make_unique<StuartLandau>();
  if (name == "van-der-pol") return std::make_unique<VanDerPol>();
  if (name == "lorenz") return std::make_unique<Lorenz>();
  if (name == "bautin") return std::make_unique<Bautin>();
  if (name == "bogdanov-takens") return std::make_unique<BogdanovTakens>();
  throw InputError(
      fmt::format("unknown model '{}' (known: {})", name, fmt::join(model_names(), ", ")));
}

}  // namespace stsp
