"""CLI sub-commands of this room (placeholder until the room is built)."""


def register(sub) -> None:
    return None
