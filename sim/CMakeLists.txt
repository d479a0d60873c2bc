# The simulated laboratory: the world library (world/) and the `sim` executable (app/).
cleaning_add_subdirectories()
