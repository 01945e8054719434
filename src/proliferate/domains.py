"""What the engine and the analysis must agree on about a run's domain.

One function per question, so that the two can never disagree (a walled channel was
once analysed as periodic because periodicity was read off the word "channel").
"""


def period_x(cfg):
    """Period across the domain (x) of a run's config, or None: the channel's width when
    its sides are periodic, None for hard side walls and for the disk."""
    if cfg["geometry"] == "channel" and not cfg["channel_walls"]:
        return float(cfg["channel_width"])
    return None
