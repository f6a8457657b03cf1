"""Python helpers of diff_drive_nav (the message modules live beside them, in .msg)."""
