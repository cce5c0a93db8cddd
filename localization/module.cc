// Placeholder until the localization module lands (see the issue that builds it).
namespace doornav::localization {
const char* ModuleName() { return "localization"; }
}  // namespace doornav::localization
