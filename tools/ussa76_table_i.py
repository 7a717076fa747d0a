"""U.S. Standard Atmosphere 1976 (NASA-TM-X-74335 / NOAA-S/T 76-1562) Table I above 86 km, typed from the
standard: the printed pressure and density at 16 geometric altitudes. Shared by the table generator
(gen_sim_reference.py) and the independent check of the equations (gen_ussa76_reference.py)."""

# geometric altitude (km), pressure (Pa), density (kg/m^3)
TABLE_I = [
    (86, 3.7338e-1, 6.958e-06), (100, 3.2011e-2, 5.604e-07), (115, 4.0096e-3, 4.289e-08),
    (130, 1.2505e-3, 8.152e-09), (150, 4.5422e-4, 2.076e-09), (175, 1.7936e-4, 6.339e-10),
    (200, 8.4736e-5, 2.541e-10), (250, 2.4767e-5, 6.073e-11), (300, 8.7704e-6, 1.916e-11),
    (400, 1.4518e-6, 2.803e-12), (500, 3.0236e-7, 5.215e-13), (600, 8.2130e-8, 1.137e-13),
    (700, 3.1908e-8, 3.070e-14), (800, 1.7036e-8, 1.136e-14), (900, 1.0873e-8, 5.759e-15),
    (1000, 7.5138e-9, 3.561e-15),
]
