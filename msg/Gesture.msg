# A recognised gesture (a trained class or a rule) and the robot action it maps to.
std_msgs/Header header
string name          # class or rule gesture, "" when nothing is recognised
float64 probability  # confidence in [0, 1]
string action        # mapped robot action (GO, LEFT, ...), "" for none
string source        # which model or rule set produced it
