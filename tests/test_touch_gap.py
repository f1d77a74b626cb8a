"""`touch.holds_bar_size`: what the fingers' gap says is between them."""

from dooropen.opener.touch import BAR_RADIUS, HELD_GAP, holds_bar_size


def test_a_bar_is_held_and_nothing_or_a_side_is_not():
    assert holds_bar_size(2 * BAR_RADIUS)  # the model's 22 mm bar
    assert holds_bar_size(0.016) and holds_bar_size(0.025)  # levers are 16-25 mm thick
    assert not holds_bar_size(0.002)  # closed on nothing
    assert not holds_bar_size(0.06)  # a finger stopped on the bar's side
    lo, hi = HELD_GAP
    assert not holds_bar_size(lo) and not holds_bar_size(hi)  # the range is open
