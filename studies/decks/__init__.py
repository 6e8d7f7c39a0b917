"""The decks and their MoorDyn references: python -m studies.decks.NAME."""
