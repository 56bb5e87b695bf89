"""What every capability shares: constants, errors, Coulomb forces, Kepler, validators, design-file
reading, output writing, verdicts and text. Nothing here imports a capability or a renderer."""
