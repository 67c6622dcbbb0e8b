"""The supervisor specification (supervisor.json as one type) and the transitions Machine built from it."""
