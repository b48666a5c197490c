"""The 3-RPS module type (Lee & Shah 1988; Tsai 1999): :class:`.module.Rps3`."""
