"""The physical constants and stated defaults the package uses, each in one place with its source.

References
----------
.. [1] ASTM E1300-09a and the GFPM of Beason & Morgan 1984 (Young's modulus of glass); docs/sources.md, Load on
   a pane (the psf) and Plate stress and frequency (Poisson's ratio and density: the project's values).
.. [2] H. W. Carlson, NASA TP-1122, 1978, as transcribed (K_R = 2.0 for rigid ground); docs/sources.md, Ground
   reflection factor (the default 1.9 is an assumption).
.. [3] CGPM 1901, the standard acceleration of gravity (also that of the US Standard Atmosphere 1976).
"""

__all__ = ["PSF_PA", "STANDARD_GRAVITY", "GROUND_REFLECTION_FACTOR", "GLASS_YOUNG_MODULUS", "GLASS_POISSON",
           "GLASS_DENSITY"]

#: One pound-force per square foot in Pa, rounded (47.8803; docs/sources.md, Load on a pane). [Pa]
PSF_PA = 47.880

#: Standard acceleration of gravity, g_0 (a kilogram-force in newtons). [m/s^2]
STANDARD_GRAVITY = 9.80665

#: Default ground reflection factor K_R [uncertain: 1.8-1.9 is common practice, not verified; 2.0 is rigid ground].
GROUND_REFLECTION_FACTOR = 1.9

#: Glass constants of the plate formula: Young's modulus [Pa], Poisson's ratio [-], density [kg/m^3].
GLASS_YOUNG_MODULUS = 71.7e9
GLASS_POISSON = 0.22
GLASS_DENSITY = 2500.0
