// Placeholder until the navigation module lands (see the issue that builds it).
namespace doornav::navigation {
const char* ModuleName() { return "navigation"; }
}  // namespace doornav::navigation
