# examples: written by the CLI work
