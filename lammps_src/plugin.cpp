/* bondgran: the styles as a LAMMPS plugin (LAMMPS 2022 or later with the PLUGIN package):
   'plugin load libbondgran_plugin.so', or every plugin of a folder at start-up with
   LAMMPS_PLUGIN_PATH. Registers every style and command of register.h's lists, the companion
   fixes included, through the plugin API, so that 'plugin list' shows them and 'plugin unload'
   removes them; but the two dump styles, which the PLUGIN package of 4 Feb 2025 cannot load
   ("Loading plugins for dump styles not yet implemented"), go straight into LAMMPS's dump map,
   as bondgran_register() does: they work, and 'plugin list' does not show them. Built only
   against a LAMMPS source tree (CMake option BONDGRAN_LAMMPS_SOURCE). */

#include "bondgran_styles.h"
#include "register.h"

#include "lammpsplugin.h"
#include "version.h"

#include <dlfcn.h>
#include <type_traits>

using namespace LAMMPS_NS;

namespace {

void set_creator(lammpsplugin_t &plugin, void *(*create)(void *))
{
  plugin.creator.v1 = (lammpsplugin_factory1 *) create;
}
void set_creator(lammpsplugin_t &plugin, void *(*create)(void *, int, char **))
{
  plugin.creator.v2 = (lammpsplugin_factory2 *) create;
}
// a style through the plugin API (creator v1 or v2, as its constructor takes); a dump style
// straight into the dump map
template <typename Make, typename T>
void add(void *lmp, lammpsplugin_t &plugin, lammpsplugin_regfunc register_plugin)
{
  if constexpr (std::is_same<Make, BondgranStyles::dump>::value) {
    BondgranStyles::map((BondgranStyles::dump *) nullptr, (LAMMPS *) lmp)[plugin.name] =
        &BondgranStyles::dump::create<T>;
  } else {
    set_creator(plugin, &Make::template plugin<T>);
    (*register_plugin)(&plugin, lmp);
  }
}

}    // namespace

#define BONDGRAN_PLUGIN(KIND, STYLE, NAME, CLASS)                                          \
  plugin.style = #STYLE;                                                                   \
  plugin.name = NAME;                                                                      \
  plugin.info = "bondgran " #STYLE " " NAME;                                               \
  add<BondgranStyles::STYLE, CLASS>(lmp, plugin, register_plugin);

extern "C" void lammpsplugin_init(void *lmp, void *handle, void *regfunc)
{
  // the dump styles are not plugins LAMMPS unloads before it deletes its dumps: the library
  // stays mapped until the process ends (else LAMMPS's exit, which closes every plugin first,
  // deletes the dumps through unmapped code)
  Dl_info self;
  if (dladdr((void *) &lammpsplugin_init, &self) && self.dli_fname)
    dlopen(self.dli_fname, RTLD_NOW | RTLD_NOLOAD | RTLD_NODELETE);
  auto register_plugin = (lammpsplugin_regfunc) regfunc;
  lammpsplugin_t plugin;
  plugin.version = LAMMPS_VERSION;
  plugin.author = "the bondgran project";
  plugin.handle = handle;
  BONDGRAN_STYLE_LIST(BONDGRAN_PLUGIN)
  BONDGRAN_COMPANION_LIST(BONDGRAN_PLUGIN)
}
