"""What the thrusters deliver: their actual forces as predicted, and what each piece can reach next step."""
