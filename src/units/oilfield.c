/*
 * The oilfield's unit names that UDUNITS-2 does not know, each defined in
 * units it does (src/units/units.h): added to every unit system the library
 * opens. One line each; a new name is one more line. (UDUNITS-2 itself has ft, in, lbf, klbf, ft.lbf and kft.lbf,
 * rpm, psi, degree, US_liquid_gallon, ...; its "gal" is the galileo, an
 * acceleration, hence galUS.)
 */
#include <stddef.h>

#include "units/units.h"

const ss_unit_name ss_oilfield_units[] = {
    {"lbm", "lb", "pound mass"},
    {"galUS", "231 in^3", "US gallon, exactly (UDUNITS-2's US_liquid_gallon is 3.785412e-3 m^3, rounded)"},
    {"ppg", "lbm/galUS", "mud density, pounds per US gallon"},
    {"sg", "1000 kg/m^3", "specific gravity as a density (water = 1000 kg/m^3)"},
    {"deg", "degree", "degree of arc"},
    {"dega", "degree", "degree of arc, as WITSML writes it"},
    {"rev", "revolution", "revolution (2 pi rad)"},
    {"kNm", "kN m", "kilonewton metre"},
    {NULL, NULL, NULL},
};
