"""The walking pattern: 3-D LIPM (eq. 1-2), the MWPG's command states and ZMP variation, swing feet."""
