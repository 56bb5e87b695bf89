"""Generic linear-control tools: the Routh-Hurwitz array (numeric or CasADi-symbolic) and symbolic
characteristic polynomials with their readable forms."""
