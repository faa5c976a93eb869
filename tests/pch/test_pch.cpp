// Compiles tests/pch/test_pch.hpp once, for every test executable to reuse.
