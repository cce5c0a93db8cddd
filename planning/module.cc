// Placeholder until the planning module lands (see the issue that builds it).
namespace doornav::planning {
const char* ModuleName() { return "planning"; }
}  // namespace doornav::planning
