# Tests that need VTK for file IO: real volumes from ../shared/data, and the isokd tool itself.
