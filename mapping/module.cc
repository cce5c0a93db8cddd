// Placeholder until the mapping module lands (see the issue that builds it).
namespace doornav::mapping {
const char* ModuleName() { return "mapping"; }
}  // namespace doornav::mapping
