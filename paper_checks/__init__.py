"""paper_checks: the published claims (claims.yaml), measured from results/ and reported."""
