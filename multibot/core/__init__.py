"""The "Clue Core": rule text, preprocessing, task split, validation, dispatch, shared landmarks."""
