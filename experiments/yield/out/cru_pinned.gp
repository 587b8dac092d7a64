pinned_listing = 0.0
pinned_tuned = 74.3
pinned_listing_rk4 = 0.0
pinned_tuned_rk4 = 0.0
