"""The physics: load signatures, the exact SDOF solver, the Figure 20 envelope, glass strength and breakage, the overpressure quadrature, the standard atmosphere and Carlson's boom prediction."""
