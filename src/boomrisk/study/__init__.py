"""Study machinery: scenarios, designs, shards, aggregates, breakage statistics, campaigns, precision and sensitivity."""
