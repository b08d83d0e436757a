"""The error of the durability package."""


class DurabilityError(ValueError):
    """Input the durability analysis cannot use; the message names the key, the value and what is allowed."""
