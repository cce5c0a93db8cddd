// Placeholder until the simulator lands.
namespace doornav::sim {
const char* ModuleName() { return "sim"; }
}  // namespace doornav::sim
